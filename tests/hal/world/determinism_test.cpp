#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "world_test_util.hpp"

namespace ff::hal::world {
namespace {
using test::makeRenderer;
using test::makeWorld;

std::vector<std::uint8_t> renderSequence(const World& w, std::uint64_t seed, int block) {
  RenderConfig rc;
  rc.sensor.seed = seed;
  rc.geometryBlock_px = block;
  auto r = makeRenderer(w, rc);
  std::vector<std::uint8_t> bytes;
  for (int k = 0; k < 5; ++k) {
    const double t = 2.0 + k / 30.0;
    const RenderedFrame f = r->render(test::trailing(w, t), t);
    bytes.insert(bytes.end(), f.yuyv.data, f.yuyv.data + f.yuyv.stride_bytes * f.yuyv.height_px);
  }
  return bytes;
}

TEST(WorldDeterminism, SameSeedSamePosesGiveIdenticalBytes) {
  WorldConfig c = defaultWorldConfig();
  addDistractors(c);
  const World w = makeWorld(c);
  for (int block : {1, 2}) {
    const auto a = renderSequence(w, 42, block), b = renderSequence(w, 42, block);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size())) << "block " << block;
  }
}

// Recorded frames: the renderer's output for fixed shots must not change by accident (a refactor
// that changes float order shows here). If a change of the world's model is intended, update the
// hashes (the failure message prints the new ones) and say why in the commit.
std::uint64_t fnv1a(std::uint64_t h, const void* p, std::size_t n) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001B3ULL;
  return h;
}

std::uint64_t goldenHash(const World& w, int block, bool reference) {
  RenderConfig rc;
  rc.sensor.seed = 11;
  rc.geometryBlock_px = block;
  rc.referenceTracer = reference;
  auto r = makeRenderer(w, rc);
  std::uint64_t h = 0xCBF29CE484222325ULL;
  const std::pair<Pose2, double> shots[] = {{test::trailing(w, 2.5), 2.5}, {test::trailing(w, 7.0, 0.7), 7.0},
                                            {test::trailing(w, 13.0), 13.0}, {Pose2{20.0, 0.5, 3.0}, 10.0},
                                            {Pose2{-30.0, 10.0, 2.0}, 1.0}};
  for (const auto& [pose, t] : shots) {
    const RenderedFrame f = r->render(pose, t);
    h = fnv1a(h, f.yuyv.data, static_cast<std::size_t>(f.yuyv.stride_bytes) * f.yuyv.height_px);
    h = fnv1a(h, f.bgr.data, static_cast<std::size_t>(f.bgr.stride_bytes) * f.bgr.height_px);
    h = fnv1a(h, r->labels(), static_cast<std::size_t>(r->width()) * r->height());
    for (const FootPx& fp : f.feetPx) {
      const float v[4] = {fp.contact_px.x_px, fp.contact_px.y_px, fp.lowest_px.x_px, fp.lowest_px.y_px};
      h = fnv1a(h, v, sizeof v);
      h = fnv1a(h, &fp.inView, 1);
    }
    h = fnv1a(h, &f.exposure.exposure_ms, sizeof(double));
    h = fnv1a(h, &f.exposure.gain, sizeof(double));
    h = fnv1a(h, &f.illuminance_lx, sizeof(double));
  }
  return h;
}

TEST(WorldDeterminism, FramesMatchTheRecordedHashes) {
  WorldConfig c = defaultWorldConfig();
  addDistractors(c);
  const World w = makeWorld(c);
  const std::uint64_t want[2] = {0xb5695f34c8774287ULL, 0x83d44e5e572e74edULL};  // block 1, block 2
  for (int block : {1, 2}) {
    const std::uint64_t fast = goldenHash(w, block, false);
    EXPECT_EQ(fast, want[block - 1]) << "block " << block << ": now 0x" << std::hex << fast;
  }
}

TEST(WorldDeterminism, DifferentSeedsGiveDifferentNoise) {
  const World w = makeWorld(defaultWorldConfig());
  const auto a = renderSequence(w, 1, 1), b = renderSequence(w, 2, 1);
  ASSERT_EQ(a.size(), b.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != b[i];
  EXPECT_GT(differ, a.size() / 10);
}

TEST(WorldDeterminism, ResetRestartsTheSequence) {
  const World w = makeWorld(defaultWorldConfig());
  auto r = makeRenderer(w, RenderConfig{});
  const RenderedFrame f1 = r->render(Pose2{}, 1.0);
  const std::vector<std::uint8_t> first(f1.yuyv.data, f1.yuyv.data + 640 * 480 * 2);
  (void)r->render(Pose2{}, 1.1);
  r->reset();
  const RenderedFrame f2 = r->render(Pose2{}, 1.0);
  EXPECT_EQ(0, std::memcmp(first.data(), f2.yuyv.data, first.size()));
}

}  // namespace
}  // namespace ff::hal::world

namespace ff::hal::world {
namespace {

TEST(WorldRobustness, NonFinitePoseGivesAnInvalidBlackFrame) {
  const World w = test::makeWorld(defaultWorldConfig());
  auto r = test::makeRenderer(w, RenderConfig{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Pose2& p : {Pose2{nan, 0.0, 0.0}, Pose2{0.0, 0.0, std::numeric_limits<double>::infinity()}, Pose2{0.0, 1e300, 0.0}}) {
    const RenderedFrame f = r->render(p, 1.0);
    EXPECT_FALSE(f.valid);
    ASSERT_TRUE(f.yuyv.valid());
    EXPECT_EQ(f.yuyv.data[0], 16);
    EXPECT_EQ(f.yuyv.data[1], 128);
    EXPECT_FALSE(f.feetPx[0].inView);
  }
  EXPECT_FALSE(r->render(Pose2{}, nan).valid);
  // Outside the corridor: still a frame, no crash.
  const RenderedFrame out = r->render(Pose2{-30.0, 10.0, 2.0}, 1.0);
  EXPECT_TRUE(out.valid);
  EXPECT_TRUE(r->render(Pose2{}, 1.0).valid);
}

}  // namespace
}  // namespace ff::hal::world
