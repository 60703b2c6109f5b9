// WorldCamera (hal/sim/world_camera): the capture grid, ready times from the exposure the sensor
// actually used, dropped frames when the caller is late, the one outstanding frame, exposure
// control and determinism. Time from a SimClock in auto-advance mode (sleepUntil jumps), so the
// tests do not depend on the machine's speed.
#include <cstring>
#include <stdexcept>
#include <vector>

#include "footfollow/core/contract.hpp"
#include "footfollow/hal/sim/sim_clock.hpp"
#include "footfollow/hal/sim/world_camera.hpp"
#include "world_test_util.hpp"

namespace ff::hal::sim {
namespace {
using world::Pose2;

// A fixed robot pose; records the times it was asked for.
struct FixedPose final : world::PoseSource {
  explicit FixedPose(Pose2 p) : pose(p) {}
  Pose2 robotPose(std::int64_t t_ns) const override {
    asked.push_back(t_ns);
    return pose;
  }
  Pose2 pose;
  mutable std::vector<std::int64_t> asked;
};

std::int64_t grid(std::int64_t m) { return static_cast<std::int64_t>(static_cast<double>(m) * 1e9 / 30.0); }
std::int64_t ns(double ms) { return static_cast<std::int64_t>(ms * 1e6 + 0.5); }

// A small camera (160 x 120) behind the target person in the default world.
struct Rig {
  explicit Rig(std::int64_t start_ns, double readout_ms = 2.5, double fps = 30.0)
      : world(world::test::makeWorld(world::defaultWorldConfig())),
        renderer(world::test::makeRenderer(world, config())),
        pose(world::test::trailing(world, 3.0)),
        clock(SimClock::Mode::kAutoAdvance, start_ns),
        camera(*renderer, pose, clock, WorldCameraConfig{fps, readout_ms}) {}
  static world::RenderConfig config() {
    world::RenderConfig rc;
    rc.sensor.width_px = 160;
    rc.sensor.height_px = 120;
    rc.camera.f_px = 125.0;
    rc.camera.cx_px = 79.5;
    rc.camera.cy_px = 59.5;
    rc.labels = false;
    return rc;
  }
  world::World world;
  std::unique_ptr<world::WorldRenderer> renderer;
  FixedPose pose;
  SimClock clock;
  WorldCamera camera;
};

TEST(WorldCamera, StartRoundsUpToTheGridAndAFrameIsReadyAfterItsExposureAndReadout) {
  Rig r(1000000001);  // just after grid index 30 (1 s): the grid starts at index 31
  ASSERT_TRUE(r.camera.open());
  EXPECT_EQ(r.camera.nextReady_ns(), INT64_MAX);
  ASSERT_TRUE(r.camera.start());
  const double exp_ms = r.renderer->sensor().nextExposure_ms();
  EXPECT_EQ(r.camera.nextReady_ns(), grid(31) + ns(exp_ms) + ns(2.5));
  auto f = r.camera.acquire(1000);
  ASSERT_TRUE(f) << faultName(f.error());
  EXPECT_EQ(f->sequence, 0u);
  EXPECT_EQ(f->t_capture_ns, grid(31));
  EXPECT_EQ(r.clock.now_ns(), grid(31) + ns(exp_ms) + ns(2.5));  // slept exactly until ready
  EXPECT_EQ(r.camera.lastFrame().exposure.exposure_ms, exp_ms);  // the exposure it really used
  EXPECT_EQ(r.camera.lastFrame().t_s, static_cast<double>(grid(31)) / 1e9);
  ASSERT_EQ(r.pose.asked.size(), 1u);
  EXPECT_EQ(r.pose.asked[0], grid(31));  // posed at the exposure start
  EXPECT_TRUE(f->image.valid());
  EXPECT_EQ(f->image.data, r.camera.lastFrame().yuyv.data);
  r.camera.release(*f);
}

TEST(WorldCamera, ReadyTimesFollowTheExposureTheAutoExposureChose) {
  Rig r(1000000000, 0.0);
  ASSERT_TRUE(r.camera.open());
  ASSERT_TRUE(r.camera.start());
  std::vector<double> exposures;
  for (int k = 0; k < 12; ++k) {
    const std::int64_t announced = r.camera.nextReady_ns();
    auto f = r.camera.acquire(1000);
    ASSERT_TRUE(f) << k << ": " << faultName(f.error());
    EXPECT_EQ(f->sequence, static_cast<std::uint32_t>(k));
    EXPECT_EQ(f->t_capture_ns, grid(30 + k));
    const double used = r.camera.lastFrame().exposure.exposure_ms;
    EXPECT_EQ(r.clock.now_ns(), f->t_capture_ns + ns(used)) << k;
    EXPECT_EQ(announced, r.clock.now_ns()) << k;
    exposures.push_back(used);
    r.camera.release(*f);
  }
  // AE moved the exposure (else the test would not tell the ready time follows it).
  EXPECT_NE(exposures.front(), exposures.back());
}

TEST(WorldCamera, ALateCallerGetsTheLatestReadyFrameAndTheOthersAreDropped) {
  Rig r(1000000000);
  ASSERT_TRUE(r.camera.open());
  ASSERT_TRUE(r.camera.start());
  auto a = r.camera.acquire(1000);
  ASSERT_TRUE(a);
  r.camera.release(*a);
  const std::int64_t delay = r.camera.nextReady_ns() - grid(31);  // exposure of the next frame + readout
  r.clock.advanceBy(grid(4) + grid(1) / 2);                      // 4.5 periods late
  const std::int64_t now = r.clock.now_ns();
  std::int64_t want = 1;
  while (grid(30 + want + 1) + delay <= now) ++want;
  ASSERT_GE(want, 4);
  r.pose.asked.clear();
  auto b = r.camera.acquire(0);
  ASSERT_TRUE(b) << faultName(b.error());
  EXPECT_EQ(b->sequence, static_cast<std::uint32_t>(want));
  EXPECT_EQ(b->t_capture_ns, grid(30 + want));
  EXPECT_EQ(r.clock.now_ns(), now);  // no wait: it was ready
  ASSERT_EQ(r.pose.asked.size(), 1u);  // the dropped frames are not rendered
  EXPECT_EQ(r.pose.asked[0], grid(30 + want));
  r.camera.release(*b);
  auto c = r.camera.acquire(1000);  // then on the grid again
  ASSERT_TRUE(c);
  EXPECT_EQ(c->sequence, b->sequence + 1);
  r.camera.release(*c);
}

TEST(WorldCamera, NotReadyWithinTheTimeoutIsATimeout) {
  Rig r(1000000000);
  ASSERT_TRUE(r.camera.open());
  ASSERT_TRUE(r.camera.start());
  const std::int64_t ready = r.camera.nextReady_ns();
  ASSERT_GT(ready - r.clock.now_ns(), ns(2.0));
  auto f = r.camera.acquire(1);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error(), Fault::kTimeout);
  EXPECT_EQ(r.clock.now_ns(), 1000000000 + ns(1.0));  // slept the timeout, no more
  EXPECT_EQ(r.camera.acquire(0).error(), Fault::kTimeout);
  EXPECT_EQ(r.clock.now_ns(), 1000000000 + ns(1.0));
  auto g = r.camera.acquire(1000);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->sequence, 0u);
  EXPECT_EQ(r.clock.now_ns(), ready);
  r.camera.release(*g);
}

void throwingHandler(const char*, const char* name, const char*, int) { throw std::logic_error(name); }

TEST(WorldCamera, OneFrameOutstandingAtATime) {
  Rig r(1000000000);
  ASSERT_TRUE(r.camera.open());
  ASSERT_TRUE(r.camera.start());
  auto f = r.camera.acquire(1000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->buffer_index, 0);
  const std::int64_t t = r.clock.now_ns();
  EXPECT_EQ(r.camera.acquire(1000).error(), Fault::kTimeout);  // the one buffer is the caller's
  EXPECT_EQ(r.clock.now_ns(), t);
  Frame other = *f;
  other.sequence += 1;
  const ContractHandler old = setContractHandler(&throwingHandler);
  EXPECT_THROW(r.camera.release(other), std::logic_error);
  r.camera.release(*f);
  EXPECT_THROW(r.camera.release(*f), std::logic_error);  // twice
  setContractHandler(old);
  auto g = r.camera.acquire(1000);
  ASSERT_TRUE(g);
  r.camera.stop();
  r.camera.release(*g);  // after stop(): ignored
  EXPECT_EQ(r.camera.acquire(0).error(), Fault::kIo);
}

TEST(WorldCamera, ManualExposureIsHonouredWithinTheSensorLimits) {
  Rig r(1000000000, 0.0);
  EXPECT_EQ(r.camera.exposure().error(), Fault::kIo);
  EXPECT_EQ(r.camera.setExposure(ExposureSettings{false, 5.0f, 2.0f}).error(), Fault::kIo);
  ASSERT_TRUE(r.camera.open());
  const double row_ms = r.renderer->sensor().rowTime_s() * 1e3;
  ASSERT_TRUE(r.camera.setExposure(ExposureSettings{false, 5.0f, 2.0f}));
  auto e = r.camera.exposure();
  ASSERT_TRUE(e);
  EXPECT_FALSE(e->auto_exposure);
  EXPECT_NEAR(e->exposure_ms, 5.0, 0.5 * row_ms + 1e-6);  // whole sensor rows
  EXPECT_EQ(e->gain, 2.0f);
  ASSERT_TRUE(r.camera.start());
  const double set_ms = r.renderer->sensor().nextExposure_ms();
  for (int k = 0; k < 4; ++k) {  // AE off: every frame with the set exposure
    auto f = r.camera.acquire(1000);
    ASSERT_TRUE(f);
    EXPECT_EQ(r.camera.lastFrame().exposure.exposure_ms, set_ms);
    EXPECT_EQ(r.camera.lastFrame().exposure.gain, 2.0);
    EXPECT_EQ(r.clock.now_ns(), f->t_capture_ns + ns(set_ms));
    r.camera.release(*f);
  }
  // Beyond the limits: exposure at most the sensor's maximum (<= the period), gain at most maxGain.
  ASSERT_TRUE(r.camera.setExposure(ExposureSettings{false, 500.0f, 100.0f}));
  const auto& sc = r.renderer->sensor().config();
  e = r.camera.exposure();
  EXPECT_LE(e->exposure_ms, sc.maxExposure_ms);
  EXPECT_GT(e->exposure_ms, sc.maxExposure_ms - row_ms);
  EXPECT_LE(e->exposure_ms, 1000.0 / 30.0);
  EXPECT_EQ(e->gain, static_cast<float>(sc.maxGain));
  EXPECT_EQ(r.camera.setExposure(ExposureSettings{false, -1.0f, 1.0f}).error(), Fault::kBadArgument);
  // Back to auto: AE moves the exposure again.
  ASSERT_TRUE(r.camera.setExposure(ExposureSettings{true, 0.0f, 0.0f}));
  EXPECT_TRUE(r.camera.exposure()->auto_exposure);
  const float before = r.camera.exposure()->exposure_ms * r.camera.exposure()->gain;
  for (int k = 0; k < 3; ++k) {
    auto f = r.camera.acquire(1000);
    ASSERT_TRUE(f);
    r.camera.release(*f);
  }
  EXPECT_LT(r.camera.exposure()->exposure_ms * r.camera.exposure()->gain, before);  // it was overexposed
}

std::vector<std::uint8_t> run(std::int64_t lateBy_ns) {
  Rig r(1234567890);
  EXPECT_TRUE(r.camera.open());
  EXPECT_TRUE(r.camera.start());
  std::vector<std::uint8_t> bytes;
  for (int k = 0; k < 5; ++k) {
    if (k == 2) r.clock.advanceBy(lateBy_ns);
    auto f = r.camera.acquire(1000);
    EXPECT_TRUE(f);
    if (!f) break;
    const auto* p = reinterpret_cast<const std::uint8_t*>(&f->t_capture_ns);
    bytes.insert(bytes.end(), p, p + sizeof f->t_capture_ns);
    bytes.push_back(static_cast<std::uint8_t>(f->sequence));
    bytes.insert(bytes.end(), f->image.data, f->image.data + f->image.stride_bytes * f->image.height_px);
    r.camera.release(*f);
  }
  return bytes;
}

TEST(WorldCamera, TheSameClockReadingsAndPosesGiveTheSameFrames) {
  const auto a = run(100000000), b = run(100000000), c = run(0);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size()));
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(0, std::memcmp(a.data(), c.data(), a.size()));  // late: other frames (a sanity check)
}

TEST(WorldCamera, BadConfigAndRestart) {
  EXPECT_EQ(Rig(0, 0.0, 25.0).camera.open().error(), Fault::kBadArgument);  // the sensor runs at 30 fps
  EXPECT_EQ(Rig(0, -1.0).camera.open().error(), Fault::kBadArgument);
  Rig r(1000000000);
  EXPECT_EQ(r.camera.start().error(), Fault::kIo);
  ASSERT_TRUE(r.camera.open());
  ASSERT_TRUE(r.camera.start());
  auto f = r.camera.acquire(1000);
  ASSERT_TRUE(f);
  r.camera.release(*f);
  r.camera.stop();
  EXPECT_EQ(r.camera.nextReady_ns(), INT64_MAX);
  r.clock.advanceBy(123456789);
  std::int64_t m = 0;
  while (grid(m) < r.clock.now_ns()) ++m;
  ASSERT_GT(grid(m), r.clock.now_ns());  // off the grid: start() rounds up
  ASSERT_TRUE(r.camera.start());  // a new start on the same grid, sequence from 0
  auto g = r.camera.acquire(1000);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->sequence, 0u);
  EXPECT_EQ(g->t_capture_ns, grid(m));
  r.camera.release(*g);
  r.camera.close();
  EXPECT_EQ(r.camera.acquire(0).error(), Fault::kIo);
}

}  // namespace
}  // namespace ff::hal::sim
