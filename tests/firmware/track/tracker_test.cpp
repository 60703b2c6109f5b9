#include "footfollow/track/feet_tracker.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "synthetic_scene.hpp"

namespace ff::track {
namespace {

constexpr float kDt = 1.0f / 30.0f;

using test::Frame;

Frame renderYuyv(const test::Scene& sc) {
  Frame f;
  f.buf = test::rgbToYuyv(test::renderRgb(sc), sc.width, sc.height);
  f.view = test::yuyvView(f.buf, sc.width, sc.height);
  return f;
}

std::unique_ptr<FeetTracker> makeTracker(const TrackerConfig& cfg) {
  auto t = std::make_unique<FeetTracker>();
  EXPECT_TRUE(t->init(cfg));
  return t;
}

RectPx shoesBox(const test::Scene& sc) {
  const auto& a = sc.shoe[0];
  const auto& b = sc.shoe[1];
  return {static_cast<int>(a.cx_px - a.w_px / 2), static_cast<int>(std::min(a.bottom_px - a.h_px, b.bottom_px - b.h_px)),
          static_cast<int>(b.cx_px + b.w_px / 2), static_cast<int>(std::max(a.bottom_px, b.bottom_px))};
}

TEST(TrackerConfig, DefaultsAreValidAndBadFieldsAreNamed) {
  TrackerConfig c;
  EXPECT_EQ(c.firstInvalidField(), nullptr);
  EXPECT_TRUE(c.validate());
  EXPECT_EQ(c.particles_per_foot, 1200);
  EXPECT_FLOAT_EQ(c.lowest_threshold, 1e-5f);
  const auto bad = [](auto mutate) {
    TrackerConfig k;
    mutate(k);
    EXPECT_FALSE(k.validate());
    return std::string(k.firstInvalidField() ? k.firstInvalidField() : "");
  };
  EXPECT_EQ(bad([](TrackerConfig& k) { k.particles_per_foot = cap::kMaxParticles + 1; }), "particles_per_foot");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.particles_per_foot = 0; }), "particles_per_foot");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.noise.pos_px = NAN; }), "noise.pos_px");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.pool_radius_px = 9; }), "pool_radius_px");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.acc_sigma_px = -1.0f; }), "acc_sigma_px");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.pool_radius_px = 3; k.roi_margin_px = 2; }), "roi_margin_px");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.background.frames = 17; }), "background.frames");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.lowest_threshold = -1.0f; }), "lowest_threshold");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.search_min_lux = NAN; }), "search_min_lux");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.reentry_fraction = 1.5f; }), "reentry_fraction");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.reentry_confidence = -0.1f; }), "reentry_confidence");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.reentry_band_px = 0; }), "reentry_band_px");
  EXPECT_EQ(bad([](TrackerConfig& k) { k.reentry_trigger_px = cap::kMaxImageHeight_px + 1; }), "reentry_trigger_px");
  TrackerConfig k;
  k.hprime_smoothing_bins = 99;
  auto t = std::make_unique<FeetTracker>();
  EXPECT_EQ(t->init(k).error(), Fault::kBadArgument);
}

TEST(FeetTracker, ErrorsBeforeLearningAndOnBadInput) {
  auto t = makeTracker({});
  test::Scene sc;
  walk(sc, 0.0);
  const Frame f = renderYuyv(sc);
  EXPECT_EQ(t->step(f.view, kDt).error(), Fault::kNoTarget);
  ASSERT_TRUE(t->learn(f.view, shoesBox(sc)));
  EXPECT_EQ(t->step(f.view, 0.0f).error(), Fault::kBadArgument);
  EXPECT_EQ(t->step(f.view, NAN).error(), Fault::kBadArgument);
  EXPECT_EQ(t->step(f.view, 5.0f).error(), Fault::kBadArgument);
  ImageView half = f.view;
  half.width_px = 320;
  EXPECT_EQ(t->step(half, kDt).error(), Fault::kBadFrame);
  EXPECT_EQ(t->step(ImageView{}, kDt).error(), Fault::kBadFrame);
  EXPECT_TRUE(t->step(f.view, kDt));
  EXPECT_EQ(t->learn(f.view, {700, 0, 800, 10}).error(), Fault::kBadArgument);
  // An all-black region has no defined H' pixel.
  std::vector<std::uint8_t> black(640 * 480 * 3, 0);
  EXPECT_EQ(t->learn(test::rgbView(black, 640, 480), {0, 0, 100, 100}).error(), Fault::kNoTarget);
}

class Acquisition : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_.background.frames = 6;
    t_ = makeTracker(cfg_);
    for (int i = 0; i < cfg_.background.frames; ++i) {
      test::Scene bg;
      bg.noise_seed = 100 + static_cast<std::uint64_t>(i);
      const Frame f = renderYuyv(bg);
      auto a = t_->acquire(f.view);
      ASSERT_TRUE(a);
      EXPECT_EQ(a->region.status, AcquireStatus::kBuildingBackground);
      ASSERT_TRUE(t_->addBackgroundFrame(f.view));
    }
    ASSERT_TRUE(t_->backgroundReady());
  }
  TrackerConfig cfg_;
  std::unique_ptr<FeetTracker> t_;
};

TEST_F(Acquisition, EmptySceneHasNoForeground) {
  test::Scene sc;
  sc.noise_seed = 555;
  auto a = t_->acquire(renderYuyv(sc).view);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->region.status, AcquireStatus::kNoForeground);
  EXPECT_FALSE(t_->learned());
}

TEST_F(Acquisition, PersonIsFoundLearnedAndFiltersStartOnTheHalves) {
  test::Scene sc;
  sc.noise_seed = 556;
  walk(sc, 0.0);
  const Frame f = renderYuyv(sc);
  auto a = t_->acquire(f.view);
  ASSERT_TRUE(a);
  ASSERT_EQ(a->region.status, AcquireStatus::kFound) << acquireStatusName(a->region.status);
  const RectPx b = a->region.box;
  // The legs reach above the searched band: the box spans from the band start to the shoe bottoms.
  EXPECT_NEAR(b.x0, sc.shoe[0].cx_px - sc.shoe[0].w_px / 2, 4.5);
  EXPECT_NEAR(b.x1, sc.shoe[1].cx_px + sc.shoe[1].w_px / 2, 4.5);
  EXPECT_NEAR(b.y1, std::max(sc.shoe[0].bottom_px, sc.shoe[1].bottom_px), 4.5);
  EXPECT_LE(b.y0, static_cast<int>(0.4f * 480) + 4);
  ASSERT_TRUE(t_->learned());
  const ParticleSet l = t_->particles(Foot::kLeft), r = t_->particles(Foot::kRight);
  const int mid = b.x0 + b.width() / 2;
  for (float x : l.x_px) ASSERT_LT(x, static_cast<float>(mid) + 0.5f);
  for (float x : r.x_px) ASSERT_GE(x, static_cast<float>(mid));
  // Shoe pixels are in the model, floor pixels are not (or barely).
  EXPECT_TRUE(t_->model().learned());
  auto s = t_->step(f.view, kDt);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->s_valid);
}

// End to end: background, acquisition (the model then holds shoes AND trousers, as in the paper),
// then 200 steps of walking. The lowest points must still find the shoe bottoms.
TEST_F(Acquisition, AcquiredPersonIsTrackedToTheShoeBottoms) {
  test::Scene sc;
  sc.noise_seed = 600;
  walk(sc, 0.0);
  auto a = t_->acquire(renderYuyv(sc).view);
  ASSERT_TRUE(a);
  ASSERT_EQ(a->region.status, AcquireStatus::kFound);
  double sum_ey = 0, max_ey = 0, sum_ex = 0, sum_sy = 0;
  int valid = 0, over10 = 0;
  for (int k = 1; k <= 200; ++k) {
    walk(sc, k * static_cast<double>(kDt));
    sc.noise_seed = 600 + static_cast<std::uint64_t>(k);
    auto o = t_->step(renderYuyv(sc).view, kDt);
    ASSERT_TRUE(o);
    if (!o->s_valid) continue;
    ++valid;
    for (int f = 0; f < 2; ++f) {
      const double sy = o->foot[f].lowest.y_px - (sc.shoe[f].bottom_px - 1.0f);
      const double ey = std::abs(sy);
      sum_sy += sy / 2;
      sum_ey += ey / 2;
      max_ey = std::max(max_ey, ey);
      over10 += ey > 10.0 ? 1 : 0;
      sum_ex += std::abs(o->foot[f].lowest.x_px - sc.shoe[f].cx_px) / 2;
    }
  }
  std::printf("acquired: valid %d  ey mean %+.2f |ey| mean %.2f max %.2f (%d foot-frames > 10 px)  |ex| mean %.2f\n", valid,
              sum_sy / valid, sum_ey / valid, max_ey, over10, sum_ex / valid);
  EXPECT_EQ(valid, 200);
  EXPECT_LT(sum_ey / valid, 4.0);
  // Default band 0.6 (docs/tracking.md, acquisition): it holds the trouser hems, so a particle on a
  // hem is sometimes the lowest point for a frame (0.35: 2.5 px worst case), but 0.6 halves the
  // error on the generator's sequences, whose dark shoes are close to the trousers. With the robust
  // lowest point (2 particles within 8 rows) such a frame can reach ~30 px: rare and bounded.
  EXPECT_LE(over10, 2 * 400 / 100);  // <= 2 % of the 400 foot-frames
  EXPECT_LT(max_ey, 40.0);
  EXPECT_LT(sum_ex / valid, 8.0);
}

// A whole frame 0.6x darker: the background's global gain takes it for a light change (no
// foreground); without the gain every pixel differs and the region is too large to be a person.
TEST_F(Acquisition, TinyBlobIsTooSmallAndAGlobalLightChangeIsNoPerson) {
  test::Scene sc;
  sc.noise_seed = 557;
  sc.person = true;
  sc.legs = false;
  sc.shoe[0] = {300, 400, 12, 10};
  sc.shoe[1] = {-100, -100, 0, 0};
  auto a = t_->acquire(renderYuyv(sc).view);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->region.status, AcquireStatus::kTooSmall);
  test::Scene dark;
  dark.brightness = 0.6f;
  a = t_->acquire(renderYuyv(dark).view);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->region.status, AcquireStatus::kNoForeground);
  EXPECT_FALSE(t_->learned());
  TrackerConfig no_gain = cfg_;
  no_gain.background.gain_compensation = false;
  auto t = makeTracker(no_gain);
  ASSERT_TRUE(t);
  for (int i = 0; i < no_gain.background.frames; ++i) {
    test::Scene bg;
    bg.noise_seed = 100 + static_cast<std::uint64_t>(i);
    ASSERT_TRUE(t->addBackgroundFrame(renderYuyv(bg).view));
  }
  a = t->acquire(renderYuyv(dark).view);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->region.status, AcquireStatus::kTooLarge);
}

struct RunStats {
  int frames = 0, s_valid = 0;
  double mean_signed_y = 0, max_err_y = 0, mean_err_y = 0, mean_err_x = 0, max_err_x = 0, min_conf = 1, mean_conf = 0;
  int line_between = 0;
};

RunStats trackWalk(Method m, int frames, float brightness_end, int pool_radius_px = 1, TrackerConfig cfg = {}) {
  cfg.method = m;
  cfg.pool_radius_px = pool_radius_px;
  auto t = makeTracker(cfg);
  test::Scene sc;
  walk(sc, 0.0);
  const auto mask = test::shoeMask(sc);
  if (!t->learn(renderYuyv(sc).view, shoesBox(sc), mask.data(), sc.width)) return {};
  RunStats st;
  for (int k = 1; k <= frames; ++k) {
    const double ts = k * static_cast<double>(kDt);
    walk(sc, ts);
    sc.noise_seed = 1000 + static_cast<std::uint64_t>(k);
    sc.brightness = 1.0f + (brightness_end - 1.0f) * static_cast<float>(k) / static_cast<float>(frames);
    auto o = t->step(renderYuyv(sc).view, kDt);
    if (!o) return st;
    ++st.frames;
    st.min_conf = std::min(st.min_conf, static_cast<double>(o->confidence));
    st.mean_conf += o->confidence;
    const float gap_l = sc.shoe[0].cx_px + sc.shoe[0].w_px / 2, gap_r = sc.shoe[1].cx_px - sc.shoe[1].w_px / 2;
    st.line_between += (o->dividing_x_px >= gap_l && o->dividing_x_px <= gap_r);
    if (!o->s_valid) continue;
    ++st.s_valid;
    for (int f = 0; f < 2; ++f) {
      const double sy = o->foot[f].lowest.y_px - (sc.shoe[f].bottom_px - 1.0f);
      st.mean_signed_y += sy / 2;
      const double ey = std::abs(sy);
      const double ex = std::abs(o->foot[f].lowest.x_px - sc.shoe[f].cx_px);
      st.max_err_y = std::max(st.max_err_y, ey);
      st.max_err_x = std::max(st.max_err_x, ex);
      st.mean_err_y += ey / 2;
      st.mean_err_x += ex / 2;
    }
  }
  st.mean_err_y /= std::max(1, st.s_valid);
  st.mean_err_x /= std::max(1, st.s_valid);
  st.mean_signed_y /= std::max(1, st.s_valid);
  st.mean_conf /= std::max(1, st.frames);
  return st;
}

void print(const char* name, const RunStats& s) {
  std::printf("%s: frames %d s_valid %d  ey mean %+.2f |ey| mean %.2f max %.2f  |ex| mean %.2f max %.2f  line-in-gap %d  conf mean %.3f min %.3f\n",
              name, s.frames, s.s_valid, s.mean_signed_y, s.mean_err_y, s.max_err_y, s.mean_err_x, s.max_err_x, s.line_between,
              s.mean_conf, s.min_conf);
}

TEST(FeetTracker, TracksAWalkingPairOfFeet) {
  const RunStats s = trackWalk(Method::kHprime, 300, 1.0f);
  print("hprime", s);
  ASSERT_EQ(s.frames, 300);
  EXPECT_EQ(s.s_valid, 300);
  EXPECT_LT(s.mean_err_y, 3.0);
  EXPECT_LT(s.max_err_y, 10.0);
  EXPECT_LT(s.mean_err_x, 6.0);
  EXPECT_LT(s.max_err_x, 15.0);
  EXPECT_GE(s.line_between, 290);
  EXPECT_GT(s.min_conf, 0.2);
}

TEST(FeetTracker, RgbBaselineTracksInConstantLight) {
  const RunStats s = trackWalk(Method::kRgb, 300, 1.0f);
  print("rgb", s);
  ASSERT_EQ(s.frames, 300);
  EXPECT_EQ(s.s_valid, 300);
  EXPECT_LT(s.mean_err_y, 3.0);
  EXPECT_LT(s.mean_err_x, 6.0);
}

// A standing pair of feet: learn from `box`, shift both shoes by shift_px, then `frames` steps;
// returns the last output (and the scene as it was stepped).
TrackOutput standAndTrack(const TrackerConfig& cfg, const RectPx& box, float shift_px, int frames, test::Scene& sc,
                          float lux = std::numeric_limits<float>::quiet_NaN()) {
  auto t = makeTracker(cfg);
  t->setIlluminance(lux);
  walk(sc, 0.0);
  const auto mask = test::shoeMask(sc);
  EXPECT_TRUE(t->learn(renderYuyv(sc).view, box, mask.data(), sc.width));
  for (auto& shoe : sc.shoe) shoe.cx_px += shift_px;
  TrackOutput last{};
  for (int k = 1; k <= frames; ++k) {
    sc.noise_seed = 3000 + static_cast<std::uint64_t>(k);
    auto o = t->step(renderYuyv(sc).view, kDt);
    EXPECT_TRUE(o);
    if (o) last = *o;
  }
  std::printf("centroids x %.1f %.1f (confidence %.2f %.2f); shoes at x %.1f and %.1f\n", last.foot[0].centroid.x_px,
              last.foot[1].centroid.x_px, last.foot[0].confidence, last.foot[1].confidence, sc.shoe[0].cx_px, sc.shoe[1].cx_px);
  return last;
}

bool onShoe(const TrackOutput& o, int f, const test::ShoeSpec& shoe) {
  return std::fabs(o.foot[f].centroid.x_px - shoe.cx_px) < 0.5f * shoe.w_px;
}

// Both filters start on the left shoe (learned from it alone); the right shoe, the same colour,
// stands 90 px away. Independent filters (exclusion 0, the paper) both stay on the left shoe;
// with mutual exclusion the less confident one is pushed off and finds the right shoe.
int filtersOnTheRightShoeAfter(float exclusion, int frames) {
  TrackerConfig cfg;
  cfg.exclusion = exclusion;
  test::Scene sc;
  walk(sc, 0.0);
  const auto& a = sc.shoe[0];
  const RectPx left{static_cast<int>(a.cx_px - a.w_px / 2), static_cast<int>(a.bottom_px - a.h_px),
                    static_cast<int>(a.cx_px + a.w_px / 2), static_cast<int>(a.bottom_px)};
  const TrackOutput o = standAndTrack(cfg, left, 0.0f, frames, sc);
  return onShoe(o, 0, sc.shoe[1]) + onShoe(o, 1, sc.shoe[1]);
}

TEST(FeetTracker, MutualExclusionSeparatesFiltersThatShareAShoe) {
  EXPECT_EQ(filtersOnTheRightShoeAfter(0.0f, 60), 0);
  EXPECT_EQ(filtersOnTheRightShoeAfter(0.7f, 60), 1);
}

// The feet vanish from where the filters are and reappear 200 px to the right (a cut in the
// video, or the robot turning fast). Without recovery the wide-jump particles drag both clouds to
// the nearer shoe and the other is never found; with it both shoes have a filter again.
int feetRefoundAfterAJump(float recovery_fraction, int frames, float min_lux = 0.0f,
                          float lux = std::numeric_limits<float>::quiet_NaN()) {
  TrackerConfig cfg;
  cfg.recovery_fraction = recovery_fraction;
  cfg.search_min_lux = min_lux;
  test::Scene sc;
  walk(sc, 0.0);
  const TrackOutput o = standAndTrack(cfg, shoesBox(sc), 200.0f, frames, sc, lux);
  int found = 0;  // shoes with a filter on them
  for (const auto& shoe : sc.shoe) found += (onShoe(o, 0, shoe) || onShoe(o, 1, shoe)) ? 1 : 0;
  return found;
}

TEST(FeetTracker, RecoveryRefindsFeetThatJumped) {
  EXPECT_LT(feetRefoundAfterAJump(0.0f, 60), 2);
  EXPECT_EQ(feetRefoundAfterAJump(0.1f, 60), 2);
}

// search_min_lux: below the gate, or with no reading, the filters do not recover (as with
// recovery off); at or above it they do.
TEST(FeetTracker, RecoveryWaitsForEnoughLight) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_LT(feetRefoundAfterAJump(0.1f, 60, 10.0f, 5.0f), 2);
  EXPECT_LT(feetRefoundAfterAJump(0.1f, 60, 10.0f, nan), 2);
  EXPECT_EQ(feetRefoundAfterAJump(0.1f, 60, 10.0f, 10.0f), 2);
  EXPECT_EQ(feetRefoundAfterAJump(0.1f, 60, 10.0f, 50.0f), 2);
  EXPECT_EQ(feetRefoundAfterAJump(0.1f, 60, 0.0f, nan), 2);  // no gate: light is not read
}

TEST(FeetTracker, HprimeSurvivesFallingLightBetterThanRgb) {
  const RunStats h = trackWalk(Method::kHprime, 300, 0.25f), r = trackWalk(Method::kRgb, 300, 0.25f);
  print("hprime dim", h);
  print("rgb dim", r);
  EXPECT_EQ(h.s_valid, 300);
  EXPECT_LT(h.mean_err_y, 4.0);
  EXPECT_GT(h.min_conf, r.min_conf);
}

// The likelihood pooling choice, measured (docs/tracking.md): single pixel vs 3x3 vs 5x5, in
// falling light where pixel noise matters most. Pooling must not break tracking at any radius.
TEST(FeetTracker, PoolingRadiusIsMeasured) {
  for (int r : {0, 1, 2}) {
    const RunStats s = trackWalk(Method::kHprime, 150, 0.25f, r);
    char name[32];
    std::snprintf(name, sizeof name, "pool r=%d dim", r);
    print(name, s);
    EXPECT_EQ(s.frames, 150);
    EXPECT_GE(s.s_valid, 140);
  }
}

// Hash of everything a step exposes.
std::uint64_t fnv(std::uint64_t h, const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
  return h;
}
std::uint64_t hashStep(std::uint64_t h, const TrackOutput& o, const FeetTracker& t) {
  const float fs[] = {o.foot[0].lowest.x_px, o.foot[0].lowest.y_px, o.foot[1].lowest.x_px, o.foot[1].lowest.y_px,
                      o.foot[0].centroid.x_px, o.foot[0].centroid.y_px, o.foot[1].centroid.x_px,
                      o.foot[1].centroid.y_px, o.dividing_x_px, o.s.x_px, o.s.y_px, o.confidence,
                      o.foot[0].ess_fraction, o.foot[1].ess_fraction};
  h = fnv(h, fs, sizeof fs);
  const int flags = (o.s_valid ? 1 : 0) | (o.foot[0].lowest_valid ? 2 : 0) | (o.foot[1].lowest_valid ? 4 : 0);
  h = fnv(h, &flags, sizeof flags);
  for (Foot f : {Foot::kLeft, Foot::kRight}) {
    const ParticleSet p = t.particles(f);
    for (auto s : {p.x_px, p.y_px, p.vx_pxps, p.vy_pxps, p.weight, p.likelihood}) h = fnv(h, s.data(), s.size_bytes());
  }
  return fnv(h, t.acc().data(), t.acc().size_bytes());
}

std::uint64_t runHash(Method m, std::uint64_t seed, int frames, bool rgb_frames) {
  TrackerConfig cfg;
  cfg.method = m;
  cfg.seed = seed;
  auto t = makeTracker(cfg);
  test::Scene sc;
  walk(sc, 0.0);
  std::vector<std::uint8_t> buf;
  const auto frame = [&](const test::Scene& s) {
    buf = test::renderRgb(s);
    if (rgb_frames) return test::rgbView(buf, s.width, s.height);
    buf = test::rgbToYuyv(buf, s.width, s.height);
    return test::yuyvView(buf, s.width, s.height);
  };
  const auto mask = test::shoeMask(sc);
  if (!t->learn(frame(sc), shoesBox(sc), mask.data(), sc.width)) return 0;
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (int k = 1; k <= frames; ++k) {
    walk(sc, k * static_cast<double>(kDt));
    sc.noise_seed = 77 + static_cast<std::uint64_t>(k);
    auto o = t->step(frame(sc), kDt);
    if (!o) return 1;
    h = hashStep(h, *o, *t);
  }
  return h;
}

TEST(FeetTracker, SameFramesAndSeedGiveBitIdenticalOutputs) {
  for (Method m : {Method::kHprime, Method::kRgb}) {
    const std::uint64_t a = runHash(m, 1, 60, false), b = runHash(m, 1, 60, false), c = runHash(m, 2, 60, false);
    EXPECT_EQ(a, b) << methodName(m);
    EXPECT_NE(a, c) << methodName(m);
  }
}

// Bit-identical across architectures: the hash of 60 steps is a constant, recorded on x86-64 and
// checked by the aarch64 suite under qemu. RGB frames and the RGB method, so the value depends only on
// this module (and core's RNG), not on the H' tables' implementation.
TEST(FeetTracker, GoldenHashIsTheSameOnEveryArchitecture) {
  const std::uint64_t h = runHash(Method::kRgb, 1, 60, true);
  std::printf("golden hash rgb/rgb24 60 steps: 0x%016llx\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, 0x5b0c686ff8f721dcULL);
}

}  // namespace
}  // namespace ff::track
