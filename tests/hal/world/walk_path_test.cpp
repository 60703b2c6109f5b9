// WalkPath (hal/sim/world/walk_path): recorded outputs for corner, leg and extrapolation cases, and
// the reasons create() gives for bad configs.
#include "footfollow/hal/sim/world/walk_path.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

namespace ff::hal::world {
namespace {

WalkPathConfig pathOf(std::initializer_list<Vec2> pts, std::initializer_list<WalkLeg> legs = {}) {
  WalkPathConfig c;
  for (const Vec2& p : pts) c.waypoints[static_cast<std::size_t>(c.waypointCount++)] = p;
  for (const WalkLeg& l : legs) c.legs[static_cast<std::size_t>(c.legCount++)] = l;
  return c;
}

std::uint64_t fnvDouble(std::uint64_t h, double v) {
  unsigned char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  for (unsigned char c : b) h = (h ^ c) * 0x100000001B3ULL;
  return h;
}

// Poses along the path (with both extrapolated ends) and body states over the whole walk.
std::uint64_t hashPath(const WalkPath& p) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  h = fnvDouble(h, p.length_m());
  h = fnvDouble(h, p.endTime_s());
  for (double s = -1.0; s <= p.length_m() + 1.0; s += 0.037) {
    const Pose2 q = p.at(s);
    h = fnvDouble(fnvDouble(fnvDouble(h, q.x_m), q.y_m), q.theta_rad);
  }
  for (double t = -0.5; t <= p.endTime_s() + 1.0; t += 0.021) {
    const BodyState b = p.stateAt(t);
    h = fnvDouble(fnvDouble(fnvDouble(h, b.s_m), b.v_mps), b.pose.theta_rad);
    h = fnvDouble(fnvDouble(h, b.pose.x_m), b.pose.y_m);
  }
  return h;
}

TEST(WalkPath, OutputsMatchTheRecordedHashes) {
  std::vector<WalkPathConfig> cs;
  cs.push_back(pathOf({{0, 0}, {5, 0}}));  // one straight leg, default speed
  // An L and a U with fillets; legs with dwell, one short enough for a triangular speed law.
  cs.push_back(pathOf({{0, 0}, {6, 0}, {6, 4}, {0, 4}}, {{3.0, 1.2, 1.5}, {3.5, 0.8, 0.0}, {0.0, 1.4, 0.5}}));
  cs.back().accel_mps2 = 0.4;
  cs.back().startDelay_s = 2.0;
  // Sharp corners (no fillet), a right turn and a reversal-like turn; step length 0.5.
  cs.push_back(pathOf({{0, 0}, {3, 0}, {3, -2}, {1, -1}}));
  cs.back().turnRadius_m = 0.0;
  cs.back().stepLength_m = 0.5;
  // Short segments: the fillet radius shrinks to fit; a collinear waypoint; an empty final leg.
  cs.push_back(pathOf({{0, 0}, {0.8, 0}, {1.6, 0}, {1.6, 0.7}, {3, 1}}, {{1.2, 1.0, 2.0}, {50.0, 1.0, 1.0}, {0.0, 1.0, 0.0}}));
  cs.back().turnRadius_m = 3.0;
  cs.back().stepLength_m = 0.3;
  // The last leg's stop is the snapped end even when end_s_m asks for less.
  cs.push_back(pathOf({{-2, 1}, {4, 3}, {5, -1}}, {{2.0, 2.0, 0.0}, {4.0, 0.5, 3.0}}));
  cs.back().accel_mps2 = 2.0;
  const std::uint64_t want[] = {0x2a099fe352e9e930ULL, 0x888bd355f905e861ULL, 0xb7d457589cb2fc71ULL, 0x3707ef15f22048acULL,
                                0xcec86fe319fb3d14ULL};
  ASSERT_EQ(cs.size(), std::size(want));
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const char* why = "unset";
    auto p = WalkPath::create(cs[k], &why);
    ASSERT_TRUE(p.has_value()) << "path " << k << ": " << (why ? why : "");
    EXPECT_EQ(why, nullptr);
    const std::uint64_t h = hashPath(*p);
    EXPECT_EQ(h, want[k]) << "path " << k << ": now 0x" << std::hex << h;
  }
}

std::string whyNot(const WalkPathConfig& c) {
  const char* why = nullptr;
  auto p = WalkPath::create(c, &why);
  EXPECT_FALSE(p.has_value());
  if (p.has_value()) return "accepted";
  EXPECT_EQ(p.error(), Fault::kBadArgument);
  return why ? why : "no reason";
}

TEST(WalkPath, BadConfigsAreRefusedWithTheirReason) {
  EXPECT_EQ(whyNot(pathOf({{0, 0}})), "walk path: needs 2..kMaxPathWaypoints waypoints");
  WalkPathConfig c = pathOf({{0, 0}, {5, 0}});
  c.legCount = kMaxWalkLegs + 1;
  EXPECT_EQ(whyNot(c), "walk path: legCount out of range");
  c = pathOf({{0, 0}, {5, 0}});
  c.accel_mps2 = 0.0;
  EXPECT_EQ(whyNot(c),
            "walk path: turnRadius_m, accel_mps2 [0.05,5], startDelay_s or stepLength_m [0.2,1.2] out of range");
  EXPECT_EQ(whyNot(pathOf({{0, 0}, {5, std::numeric_limits<double>::quiet_NaN()}})), "walk path: non-finite waypoint");
  EXPECT_EQ(whyNot(pathOf({{0, 0}, {5, 0}, {5, 0.0001}})), "walk path: coincident waypoints");
  EXPECT_EQ(whyNot(pathOf({{0, 0}, {5, 0}}, {{2.0, 3.0, 0.0}})),
            "walk path: leg cruise_mps must be in (0, 2.5] and dwell_s in [0, 3600]");
  EXPECT_EQ(whyNot(pathOf({{0, 0}, {5, 0}}, {{3.0, 1.0, 0.0}, {2.0, 1.0, 0.0}, {0.0, 1.0, 0.0}})),
            "walk path: legs' end_s_m must increase by at least one step and lie on the path");
  // Without a reason pointer the config is still refused.
  EXPECT_FALSE(WalkPath::create(pathOf({{0, 0}})).has_value());
}

}  // namespace
}  // namespace ff::hal::world
