// Camera contract: the same checks for SimCamera (host), WorldCamera (the rendered world on a
// SimClock in auto-advance mode, a fixed robot pose) and V4l2Camera (vivid inside the
// kernel-in-the-loop run; enabled when FF_TEST_V4L2_DEVICE names the device, else skipped).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>

#include "footfollow/hal/linux/linux_clock.hpp"
#include "footfollow/hal/linux/v4l2_camera.hpp"
#include "footfollow/hal/sim/sim_camera.hpp"
#include "footfollow/hal/sim/sim_clock.hpp"
#include "footfollow/hal/sim/world_camera.hpp"

namespace ff::hal {
namespace {

// Moving vertical bars; brightness follows the gain, so exposure changes are visible.
class BarsSource final : public sim::FrameSource {
 public:
  bool render(std::uint32_t seq, std::int64_t, const ExposureSettings& e, std::uint8_t* dst, int w, int h,
              int stride) override {
    for (int y = 0; y < h; ++y) {
      std::uint8_t* row = dst + static_cast<std::ptrdiff_t>(y) * stride;
      for (int x = 0; x < w; ++x) {
        const int bar = ((x + static_cast<int>(seq) * 4) / 32) % 2;
        const float yv = (bar ? 180.0f : 40.0f) * e.gain;
        row[2 * x] = static_cast<std::uint8_t>(yv > 235.0f ? 235.0f : yv);
        row[2 * x + 1] = 128;
      }
    }
    return true;
  }
};

const char* v4l2Device() {
  const char* d = std::getenv("FF_TEST_V4L2_DEVICE");
  return d != nullptr && *d != '\0' ? d : nullptr;
}

// The default world seen from a fixed pose behind the start of the walk, 320 x 240.
struct WorldUnderTest final : world::PoseSource {
  static world::World makeWorld() {
    auto w = world::World::create(world::defaultWorldConfig());
    EXPECT_TRUE(w.has_value());
    return *w;
  }
  static world::RenderConfig renderConfig() {
    world::RenderConfig rc;
    rc.sensor.width_px = 320;
    rc.sensor.height_px = 240;
    rc.camera.f_px = 250.0;
    rc.camera.cx_px = 159.5;
    rc.camera.cy_px = 119.5;
    rc.labels = false;
    return rc;
  }
  world::Pose2 robotPose(std::int64_t) const override { return world::Pose2{-1.2, 0.0, 0.0}; }
  world::World world = makeWorld();
  std::unique_ptr<world::WorldRenderer> renderer = std::move(*world::WorldRenderer::create(world, renderConfig()));
  SimClock clock{SimClock::Mode::kAutoAdvance, 1000000000};
};

struct CameraUnderTest {
  BarsSource source;
  std::unique_ptr<WorldUnderTest> world;  // before camera: outlives it
  std::unique_ptr<Camera> camera;
  int width_px = 0, height_px = 0;
  int buffers = 4;  // frames the caller may hold at once
};

class CameraContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "v4l2") {
      if (v4l2Device() == nullptr) GTEST_SKIP() << "FF_TEST_V4L2_DEVICE not set (runs inside the kernel-in-the-loop test)";
      V4l2CameraConfig c;
      c.device = v4l2Device();
      c.width_px = 640;
      c.height_px = 480;
      c.fps = 25;  // vivid's top rate at 640x480
      c.buffers = 4;
      cut_.width_px = c.width_px;
      cut_.height_px = c.height_px;
      cut_.camera = std::make_unique<V4l2Camera>(c, clock_);
    } else if (GetParam() == "world") {
      cut_.world = std::make_unique<WorldUnderTest>();
      cut_.width_px = 320;
      cut_.height_px = 240;
      cut_.buffers = 1;
      cut_.camera = std::make_unique<sim::WorldCamera>(*cut_.world->renderer, *cut_.world, cut_.world->clock,
                                                       sim::WorldCameraConfig{});
    } else {
      sim::SimCameraConfig c;
      c.width_px = 320;
      c.height_px = 240;
      c.buffers = 4;
      cut_.width_px = c.width_px;
      cut_.height_px = c.height_px;
      cut_.camera = std::make_unique<sim::SimCamera>(cut_.source, c);
    }
  }
  void TearDown() override {
    if (cut_.camera) cut_.camera->close();
  }
  Camera& cam() { return *cut_.camera; }
  LinuxClock clock_;  // before cut_: outlives the camera
  CameraUnderTest cut_;
};

TEST_P(CameraContract, DeliversValidYuyvFramesOfTheConfiguredSize) {
  ASSERT_TRUE(cam().open());
  ASSERT_TRUE(cam().start());
  auto f = cam().acquire(1000);
  ASSERT_TRUE(f) << faultName(f.error());
  EXPECT_TRUE(f->image.valid());
  EXPECT_EQ(f->image.format, PixelFormat::kYuyv);
  EXPECT_EQ(f->image.width_px, cut_.width_px);
  EXPECT_EQ(f->image.height_px, cut_.height_px);
  EXPECT_GE(f->image.stride_bytes, cut_.width_px * 2);
  EXPECT_GT(f->t_capture_ns, 0);
  EXPECT_GE(f->buffer_index, 0);
  cam().release(*f);
}

TEST_P(CameraContract, SequenceAndTimestampsIncrease) {
  ASSERT_TRUE(cam().open());
  ASSERT_TRUE(cam().start());
  std::uint32_t last_seq = 0;
  std::int64_t last_t = 0;
  for (int i = 0; i < 12; ++i) {
    auto f = cam().acquire(1000);
    ASSERT_TRUE(f) << i << ": " << faultName(f.error());
    if (i > 0) {
      EXPECT_GT(f->sequence, last_seq);
      EXPECT_GT(f->t_capture_ns, last_t);
    }
    last_seq = f->sequence;
    last_t = f->t_capture_ns;
    cam().release(*f);
  }
}

TEST_P(CameraContract, BuffersAreRecycledAndHoldingAllTimesOut) {
  ASSERT_TRUE(cam().open());
  ASSERT_TRUE(cam().start());
  Frame held[4];
  const int n = cut_.buffers;
  ASSERT_LE(n, 4);
  for (int i = 0; i < n; ++i) {
    auto f = cam().acquire(1000);
    ASSERT_TRUE(f) << faultName(f.error());
    held[i] = *f;
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) EXPECT_NE(held[i].buffer_index, held[j].buffer_index);
  auto none = cam().acquire(50);  // every buffer held: a timeout, not a device fault
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error(), Fault::kTimeout);
  for (int i = 0; i < n; ++i) cam().release(held[i]);
  for (int i = 0; i < 8; ++i) {
    auto f = cam().acquire(1000);
    ASSERT_TRUE(f) << faultName(f.error());
    cam().release(*f);
  }
}

TEST_P(CameraContract, AcquireBeforeStartIsAnErrorNotACrash) {
  EXPECT_FALSE(cam().acquire(10));
  ASSERT_TRUE(cam().open());
  EXPECT_FALSE(cam().acquire(10));
}

TEST_P(CameraContract, StopCloseAndReopen) {
  ASSERT_TRUE(cam().open());
  ASSERT_TRUE(cam().start());
  auto f = cam().acquire(1000);
  ASSERT_TRUE(f);
  cam().release(*f);
  cam().stop();
  EXPECT_FALSE(cam().acquire(10));
  cam().close();
  cam().close();  // twice is harmless
  ASSERT_TRUE(cam().open());
  ASSERT_TRUE(cam().start());
  auto g = cam().acquire(1000);
  ASSERT_TRUE(g) << faultName(g.error());
  cam().release(*g);
}

TEST_P(CameraContract, ExposureIsReadableAndSettableOrCleanlyUnsupported) {
  ASSERT_TRUE(cam().open());
  auto e = cam().exposure();
  if (!e) {
    EXPECT_EQ(e.error(), Fault::kUnsupported);
    return;
  }
  ExposureSettings want = *e;
  want.auto_exposure = false;  // manual: exposure and gain are ours to set
  want.gain = e->gain * 1.5f;
  if (want.gain < 0.1f) want.gain = 0.5f;
  auto s = cam().setExposure(want);
  EXPECT_TRUE(s || s.error() == Fault::kUnsupported);
  auto back = cam().exposure();
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->gain, want.gain, 0.05f * want.gain + 0.02f);
  ExposureSettings bad = want;
  bad.exposure_ms = -1.0f;
  EXPECT_EQ(cam().setExposure(bad).error(), Fault::kBadArgument);
}

INSTANTIATE_TEST_SUITE_P(Backends, CameraContract, ::testing::Values("sim", "world", "v4l2"),
                         [](const auto& param_info) { return param_info.param; });

// SimCamera-only behaviour: sim timestamps, dropped frames, unplug.
TEST(SimCamera, TimestampsFollowTheFrameRateAndDropsShowAsGaps) {
  BarsSource src;
  sim::SimCameraConfig c;
  c.width_px = 64;
  c.height_px = 48;
  c.fps = 25;
  sim::SimCamera cam(src, c);
  ASSERT_TRUE(cam.open());
  ASSERT_TRUE(cam.start());
  auto a = cam.acquire(0);
  ASSERT_TRUE(a);
  cam.release(*a);
  cam.dropNext(2);
  auto b = cam.acquire(0);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->sequence, a->sequence + 3);
  EXPECT_EQ(b->t_capture_ns - a->t_capture_ns, 3 * 40000000);
  cam.release(*b);
  cam.unplug();
  EXPECT_EQ(cam.acquire(0).error(), Fault::kIo);
  cam.close();
  ASSERT_TRUE(cam.open());
  ASSERT_TRUE(cam.start());
  EXPECT_TRUE(cam.acquire(0));
}

TEST(SimCamera, BadConfigIsRejected) {
  BarsSource src;
  sim::SimCameraConfig c;
  c.width_px = 63;  // YUYV needs an even width
  sim::SimCamera cam(src, c);
  EXPECT_EQ(cam.open().error(), Fault::kBadArgument);
}

TEST(V4l2Camera, MissingDeviceIsAnIoError) {
  V4l2CameraConfig c;
  c.device = "/dev/no-such-video-device";
  LinuxClock clock;
  V4l2Camera cam(c, clock);
  EXPECT_EQ(cam.open().error(), Fault::kIo);
  c.buffers = 2;  // fewer than the 4 the contract needs
  V4l2Camera cam2(c, clock);
  EXPECT_EQ(cam2.open().error(), Fault::kBadArgument);
}

}  // namespace
}  // namespace ff::hal
