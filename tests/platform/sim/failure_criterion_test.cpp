// The failure criterion on synthetic inputs (platform/sim/failure_criterion.hpp).
#include <gtest/gtest.h>

#include "footfollow/platform/sim/failure_criterion.hpp"

namespace ff::platform::sim {
namespace {

FailureSample good(double t, double lux) {
  FailureSample s;
  s.t_s = t;
  s.lux = lux;
  s.following = true;
  s.truthInView = true;
  s.errorValid = true;
  s.error_px = 10.0;
  s.distance_m = 1.3;
  return s;
}

TEST(FailureCriterion, ShortBadStreakIsForgiven) {
  FailureMonitor m;
  double t = 0.0;
  for (; t < 2.0; t += 0.1) EXPECT_FALSE(m.update(good(t, 20.0)));
  for (double u = 0; u < 0.9; u += 0.1, t += 0.1) {  // 0.9 s above X: below Y = 1 s
    FailureSample s = good(t, 15.0);
    s.error_px = 80.0;
    EXPECT_FALSE(m.update(s));
  }
  EXPECT_FALSE(m.update(good(t, 14.0)));
  EXPECT_FALSE(m.result().failed);
  EXPECT_DOUBLE_EQ(m.result().minLuxOk, 14.0);
}

TEST(FailureCriterion, LongBadStreakFailsAtItsOnset) {
  FailureMonitor m;
  for (int i = 0; i < 30; ++i) (void)m.update(good(0.1 * i, 20.0 - 0.3 * i));  // lux falls to 11.3
  bool fired = false;
  double firedAt = -1;
  for (int i = 0; i < 20 && !fired; ++i) {
    FailureSample s = good(3.0 + 0.1 * i, 11.0 - 0.5 * i);
    s.errorValid = i % 2 == 0;  // no lowest points, or a large error: both bad
    s.error_px = 200.0;
    fired = m.update(s);
    if (fired) firedAt = s.t_s;
  }
  ASSERT_TRUE(fired);
  const FailureResult& r = m.result();
  EXPECT_EQ(r.reason, FailureReason::kTrackingError);
  EXPECT_NEAR(r.failT_s, 3.0, 1e-9);    // the onset
  EXPECT_NEAR(r.failLux, 11.0, 1e-9);   // lux at the onset
  EXPECT_NEAR(r.minLuxOk, 11.3, 1e-9);  // last good frame
  EXPECT_GT(firedAt - r.failT_s, 1.0);
  EXPECT_FALSE(m.update(good(10.0, 1.0)));  // later samples ignored
  EXPECT_NEAR(m.result().minLuxOk, 11.3, 1e-9);
}

TEST(FailureCriterion, DistanceFailsAtOnce) {
  FailureMonitor m;
  (void)m.update(good(0.0, 20.0));
  FailureSample s = good(0.1, 19.0);
  s.distance_m = 5.2;  // beyond Z = 5 m
  EXPECT_TRUE(m.update(s));
  EXPECT_EQ(m.result().reason, FailureReason::kDistance);
  EXPECT_NEAR(m.result().failLux, 19.0, 1e-12);
}

TEST(FailureCriterion, FeetOutOfViewAreNotJudgedButStoppedFails) {
  FailureMonitor m;
  (void)m.update(good(0.0, 20.0));
  for (double t = 0.1; t < 3.0; t += 0.1) {
    FailureSample s = good(t, 20.0);
    s.truthInView = false;
    s.errorValid = false;
    EXPECT_FALSE(m.update(s));
  }
  FailureSample s = good(3.0, 20.0);
  s.following = false;
  s.stopped = true;
  EXPECT_TRUE(m.update(s));
  EXPECT_EQ(m.result().reason, FailureReason::kStopped);
}

TEST(FailureCriterion, UnjudgedFramesNeitherEndABadStretchNorLowerTheLux) {
  FailureMonitor m;
  (void)m.update(good(0.0, 20.0));
  FailureSample bad = good(0.1, 10.0);
  bad.error_px = 300.0;
  EXPECT_FALSE(m.update(bad));  // a bad stretch starts at 0.1 s, 10 lx
  for (double t = 0.2; t < 0.9; t += 0.1) {  // then the feet leave the image while the light falls
    FailureSample s = good(t, 5.0);
    s.truthInView = false;
    s.errorValid = false;
    EXPECT_FALSE(m.update(s));
  }
  bad.t_s = 1.2;
  bad.lux = 4.0;
  EXPECT_TRUE(m.update(bad));  // still bad when judged again: fails at the stretch's onset
  EXPECT_EQ(m.result().reason, FailureReason::kTrackingError);
  EXPECT_NEAR(m.result().failT_s, 0.1, 1e-12);
  EXPECT_NEAR(m.result().failLux, 10.0, 1e-12);
  EXPECT_NEAR(m.result().minLuxOk, 20.0, 1e-12);  // the unjudged frames at 5 lx do not count
}

TEST(FailureCriterion, NeverAcquiredAndNothingBeforeFollow) {
  FailureCriterionConfig c;
  c.acquireDeadline_s = 2.0;
  FailureMonitor m(c);
  for (double t = 0.0; t <= 2.0; t += 0.1) {
    FailureSample s = good(t, 20.0);
    s.following = false;
    s.distance_m = 10.0;  // ignored before FOLLOW
    EXPECT_FALSE(m.update(s));
  }
  FailureSample s = good(2.05, 20.0);
  s.following = false;
  EXPECT_TRUE(m.update(s));
  EXPECT_EQ(m.result().reason, FailureReason::kNeverAcquired);
}

TEST(FailureCriterion, CensoredRunKeepsTheLowestLux) {
  FailureMonitor m;
  double lux = 27.0;
  for (double t = 0; t < 10; t += 0.1, lux *= 0.97) (void)m.update(good(t, lux));
  EXPECT_FALSE(m.result().failed);
  EXPECT_NEAR(m.result().minLuxOk, lux / 0.97, 1e-9);
  EXPECT_NEAR(m.result().firstFollow_s, 0.0, 1e-12);
}

}  // namespace
}  // namespace ff::platform::sim
