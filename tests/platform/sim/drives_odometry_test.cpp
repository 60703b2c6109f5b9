// Dead reckoning of the base from the two drives' position counters: the origin, a straight line,
// a turn in place, an arc against its closed form, and the 32-bit counter wrap.
#include "footfollow/platform/sim/drives_odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace ff::platform::sim {
namespace {

using hal::cia402::DiffDriveGeometry;

// Counts of one wheel for d_m of rim travel (P3-DX geometry: 125 000 counts/m, no sign).
double countsPerMetre(const DiffDriveGeometry& g) { return g.counts_per_rev / (2.0 * 3.14159265358979323846 * g.wheel_radius_m); }

TEST(DrivesOdometry, FirstUpdateSetsTheOriginOnly) {
  DrivesOdometry o{DiffDriveGeometry{}};
  o.update(123456, -98765);
  EXPECT_EQ(o.pose().x_m, 0.0);
  EXPECT_EQ(o.pose().y_m, 0.0);
  EXPECT_EQ(o.pose().theta_rad, 0.0);
  o.update(123456, -98765);
  EXPECT_EQ(o.pose().x_m, 0.0);
}

TEST(DrivesOdometry, StraightLineWithTheMirroredRightDrive) {
  const DiffDriveGeometry g{};  // invert_right: the right drive counts down when its wheel drives forward
  const auto n = static_cast<std::int32_t>(countsPerMetre(g));
  DrivesOdometry o{g};
  o.update(0, 0);
  o.update(n, -n);
  EXPECT_NEAR(o.pose().x_m, 1.0, 1e-5);
  EXPECT_NEAR(o.pose().y_m, 0.0, 1e-12);
  EXPECT_NEAR(o.pose().theta_rad, 0.0, 1e-12);
}

TEST(DrivesOdometry, TurnInPlaceIsPureRotation) {
  const DiffDriveGeometry g{};
  const double d_m = 0.25 * 3.14159265358979323846 * g.track_width_m;  // each rim: a quarter of the track circle / 2
  const auto n = static_cast<std::int32_t>(d_m * countsPerMetre(g));
  DrivesOdometry o{g};
  o.update(0, 0);
  o.update(-n, -n);  // left wheel back, right wheel forward (mirrored drive): counter-clockwise
  EXPECT_NEAR(o.pose().theta_rad, 2.0 * d_m / g.track_width_m, 1e-4);
  EXPECT_NEAR(o.pose().x_m, 0.0, 1e-12);
  EXPECT_NEAR(o.pose().y_m, 0.0, 1e-12);
}

TEST(DrivesOdometry, ArcMatchesItsClosedForm) {
  const DiffDriveGeometry g{};
  DrivesOdometry o{g};
  const std::int32_t dl = 200, dr = 300;  // counts per update (as per 20 ms at ~0.2 m/s)
  std::int32_t l = 0, r = 0;
  o.update(l, r);
  const int steps = 2000;
  for (int i = 0; i < steps; ++i) o.update(l += dl, r -= dr);
  const double sl = steps * dl / countsPerMetre(g), sr = steps * dr / countsPerMetre(g);
  const double th = (sr - sl) / g.track_width_m, radius = 0.5 * g.track_width_m * (sr + sl) / (sr - sl);
  EXPECT_NEAR(o.pose().theta_rad, th, 1e-9);
  EXPECT_NEAR(o.pose().x_m, radius * std::sin(th), 1e-5);  // midpoint rule: chord vs arc, ~dth^2/24
  EXPECT_NEAR(o.pose().y_m, radius * (1.0 - std::cos(th)), 1e-5);
}

TEST(DrivesOdometry, CountersWrapLikeTheDrives) {
  const DiffDriveGeometry g{};
  DrivesOdometry a{g}, b{g};
  a.update(INT32_MAX - 9, INT32_MIN + 9);
  a.update(INT32_MIN + 10, INT32_MAX - 10);  // +20 and -20 across the wrap
  b.update(0, 0);
  b.update(20, -20);
  EXPECT_EQ(a.pose().x_m, b.pose().x_m);
  EXPECT_GT(a.pose().x_m, 0.0);
  EXPECT_EQ(a.pose().theta_rad, b.pose().theta_rad);
}

}  // namespace
}  // namespace ff::platform::sim
