#include "footfollow/control/limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {
using namespace ff::control;
using ff::Fault;

constexpr double kDt = 1.0 / 30.0;
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

LimitsConfig pinned() { LimitsConfig c; c.v_max_mps = 0.9; c.brake_decel_mps2 = 0.3; return c; }
Limiter make(LimitsConfig c = pinned()) { return *Limiter::create(c); }

TEST(Limits, RejectsBadConfig) {
  LimitsConfig c;
  c.v_max_mps = 0.0;
  EXPECT_EQ(Limiter::create(c).error(), Fault::kBadArgument);
  c = {};
  c.a_max_mps2 = kNan;
  EXPECT_EQ(Limiter::create(c).error(), Fault::kBadArgument);
  c = {};
  c.d_resume_m = 0.5;  // below d_stop
  EXPECT_EQ(Limiter::create(c).error(), Fault::kBadArgument);
}

TEST(Limits, CurvatureKeptUnderATenfoldError) {
  // A controller output 10x beyond both limits, held for 5 s from rest: every tick the command has
  // the curvature of the request, the speeds never exceed the limits, and it ends saturated.
  for (auto req : {VelocityCommand{9.0, 3.0}, VelocityCommand{9.0, -15.0}, VelocityCommand{2.0, 15.0},
                   VelocityCommand{0.0, -15.0}}) {
    Limiter lim = make();
    const double kappa = req.w_radps / (req.v_mps == 0.0 ? 1.0 : req.v_mps);
    LimitedCommand out;
    VelocityCommand prev{};
    for (int i = 0; i < 150; ++i) {
      out = lim.apply(req, kDt, FeetDistance{});
      ASSERT_LE(std::abs(out.cmd.v_mps), 0.9 + 1e-12);
      ASSERT_LE(std::abs(out.cmd.w_radps), 1.5 + 1e-12);
      ASSERT_LE(std::abs(out.cmd.v_mps - prev.v_mps), 0.5 * kDt + 1e-12);
      ASSERT_LE(std::abs(out.cmd.w_radps - prev.w_radps), 1.75 * kDt + 1e-12);
      if (req.v_mps != 0.0) {
        ASSERT_NEAR(out.cmd.w_radps, kappa * out.cmd.v_mps, 1e-12) << i;
      } else {
        ASSERT_EQ(out.cmd.v_mps, 0.0);
      }
      prev = out.cmd;
    }
    EXPECT_TRUE(out.flags & kLimitSpeed);
    const double k = std::min(0.9 / std::abs(req.v_mps), 1.5 / std::abs(req.w_radps));
    EXPECT_NEAR(out.cmd.v_mps, req.v_mps * k, 1e-12);
    EXPECT_NEAR(out.cmd.w_radps, req.w_radps * k, 1e-12);
  }
}

TEST(Limits, WithinLimitsPassesUnchanged) {
  Limiter lim = make();
  VelocityCommand req{0.01, -0.02};
  const LimitedCommand out = lim.apply(req, kDt, FeetDistance{true, 1.5});
  EXPECT_EQ(out.cmd.v_mps, req.v_mps);
  EXPECT_EQ(out.cmd.w_radps, req.w_radps);
  EXPECT_EQ(out.flags, 0u);
  EXPECT_EQ(out.fault, Fault::kNone);
}

TEST(Limits, AccelerationRampsUpAndDown) {
  Limiter lim = make();
  int ticks = 0;
  while (lim.apply(VelocityCommand{0.9, 0.0}, kDt, {}).cmd.v_mps < 0.9 - 1e-12) ++ticks;
  EXPECT_NEAR((ticks + 1) * kDt, 0.9 / 0.5, kDt);  // 1.8 s to full speed
  // Request zero: decelerate at a_max, not at once.
  const LimitedCommand d = lim.apply(VelocityCommand{0.0, 0.0}, kDt, {});
  EXPECT_NEAR(d.cmd.v_mps, 0.9 - 0.5 * kDt, 1e-12);
  EXPECT_TRUE(d.flags & kLimitAccel);
  // A late tick does not permit a jump beyond dt_max.
  const LimitedCommand late = lim.apply(VelocityCommand{0.0, 0.0}, 5.0, {});
  EXPECT_NEAR(late.cmd.v_mps, d.cmd.v_mps - 0.5 * 0.2, 1e-12);
}

TEST(Limits, DirectionChangeFallsBackToStraightLineRamp) {
  // From a right turn to a left turn: no point of the new ray is reachable in one tick.
  Limiter lim = make();
  for (int i = 0; i < 100; ++i) (void)lim.apply(VelocityCommand{0.5, -1.0}, kDt, {});
  const VelocityCommand before = lim.last();
  const LimitedCommand out = lim.apply(VelocityCommand{0.5, 1.0}, kDt, {});
  EXPECT_TRUE(out.flags & kLimitAccel);
  EXPECT_LE(std::abs(out.cmd.w_radps - before.w_radps), 1.75 * kDt + 1e-12);
  EXPECT_GT(out.cmd.w_radps, before.w_radps);
}

TEST(Limits, NoReversingByDefault) {
  Limiter lim = make();
  const LimitedCommand out = lim.apply(VelocityCommand{-0.5, 0.05}, kDt, {});
  EXPECT_EQ(out.cmd.v_mps, 0.0);
  EXPECT_NEAR(out.cmd.w_radps, 0.05, 1e-12);  // turn in place is kept
  EXPECT_TRUE(out.flags & kLimitReverseBlocked);
  LimitsConfig c;
  c.allow_reverse = true;
  Limiter rev = make(c);
  EXPECT_LT(rev.apply(VelocityCommand{-0.5, 0.0}, kDt, {}).cmd.v_mps, 0.0);
}

TEST(Limits, ProtectiveStopAtDStopWithHysteresis) {
  Limiter lim = make();
  for (int i = 0; i < 60; ++i) (void)lim.apply(VelocityCommand{0.6, 0.2}, kDt, FeetDistance{true, 1.2});
  ASSERT_GT(lim.last().v_mps, 0.5);
  // Just outside d_stop: still moving.
  EXPECT_GT(lim.apply(VelocityCommand{0.6, 0.2}, kDt, FeetDistance{true, 0.6001}).cmd.v_mps, 0.0);
  // Nearer than d_stop: zero at once, Fault::kTooClose.
  LimitedCommand s = lim.apply(VelocityCommand{0.6, 0.2}, kDt, FeetDistance{true, 0.5999});
  EXPECT_EQ(s.cmd.v_mps, 0.0);
  EXPECT_EQ(s.cmd.w_radps, 0.0);
  EXPECT_EQ(s.fault, Fault::kTooClose);
  EXPECT_TRUE(s.flags & kLimitTooClose);
  // Between d_stop and d_resume, and with the distance unknown: still stopped.
  EXPECT_EQ(lim.apply(VelocityCommand{0.6, 0.2}, kDt, FeetDistance{true, 0.69}).fault, Fault::kTooClose);
  EXPECT_EQ(lim.apply(VelocityCommand{0.6, 0.2}, kDt, FeetDistance{}).fault, Fault::kTooClose);
  // Beyond d_resume: ramps up again from zero.
  s = lim.apply(VelocityCommand{0.6, 0.2}, kDt, FeetDistance{true, 0.71});
  EXPECT_EQ(s.fault, Fault::kNone);
  EXPECT_GT(s.cmd.v_mps, 0.0);
  EXPECT_LE(s.cmd.v_mps, 0.5 * kDt + 1e-12);
}

TEST(Limits, NonFiniteInputGivesZeroAndStatus) {
  const VelocityCommand ok{0.3, 0.1};
  struct Case { VelocityCommand u; double dt; FeetDistance d; };
  for (const Case& c : {Case{{kNan, 0.1}, kDt, {}}, Case{{0.3, kInf}, kDt, {}}, Case{{-kInf, 0.0}, kDt, {}},
                        Case{ok, kNan, {}}, Case{ok, -1.0, {}}, Case{ok, kInf, {}}, Case{ok, kDt, {true, kNan}}}) {
    Limiter lim = make();
    for (int i = 0; i < 30; ++i) (void)lim.apply(ok, kDt, {});
    const LimitedCommand out = lim.apply(c.u, c.dt, c.d);
    EXPECT_EQ(out.cmd.v_mps, 0.0);
    EXPECT_EQ(out.cmd.w_radps, 0.0);
    EXPECT_EQ(out.fault, Fault::kBadArgument);
    EXPECT_TRUE(out.flags & kLimitSanitised);
    EXPECT_TRUE(lim.last().isZero());
  }
}

TEST(Limits, HoldIsZeroAtOnce) {
  Limiter lim = make();
  for (int i = 0; i < 60; ++i) (void)lim.apply(VelocityCommand{0.6, 0.2}, kDt, {});
  const LimitedCommand h = lim.hold();
  EXPECT_TRUE(h.cmd.isZero());
  EXPECT_TRUE(lim.last().isZero());
}

}  // namespace

namespace {
using namespace ff::control;

TEST(Limits, BrakingCapLetsTheBaseStopShortOfTheProtectiveDistance) {
  LimitsConfig c;
  c.v_max_mps = 1.2;
  c.a_max_mps2 = 100.0;  // accelerations out of the way: only the cap acts
  c.alpha_max_radps2 = 100.0;
  c.brake_decel_mps2 = 0.5;
  Limiter lim = *Limiter::create(c);
  // d = 1.6 m, d_stop 0.6: v <= sqrt(2 * 0.5 * 1.0) = 1.0 m/s; curvature kept.
  const LimitedCommand a = lim.apply({1.2, 0.6}, kDt, FeetDistance{true, 1.6});
  EXPECT_NEAR(a.cmd.v_mps, 1.0, 1e-12);
  EXPECT_NEAR(a.cmd.w_radps, 0.5, 1e-12);
  EXPECT_TRUE(a.flags & kLimitBraking);
  // Far away the speed limit binds, not the cap.
  const LimitedCommand b = lim.apply({1.2, 0.0}, kDt, FeetDistance{true, 10.0});
  EXPECT_NEAR(b.cmd.v_mps, 1.2, 1e-12);
  EXPECT_FALSE(b.flags & kLimitBraking);
  // Unknown distance: no cap (the state machine ramps down instead).
  const LimitedCommand u = lim.apply({1.2, 0.0}, kDt, FeetDistance{});
  EXPECT_NEAR(u.cmd.v_mps, 1.2, 1e-12);
  // Just beyond d_resume the cap is small but finite; a stop from it ends before d_stop.
  const LimitedCommand n = lim.apply({1.0, 0.0}, kDt, FeetDistance{true, 0.71});
  EXPECT_NEAR(n.cmd.v_mps, std::sqrt(2.0 * 0.5 * 0.11), 1e-12);
  EXPECT_LE(n.cmd.v_mps * n.cmd.v_mps / (2.0 * 0.5), 0.71 - 0.6 + 1e-12);
}

TEST(Limits, BrakeDecelMustBePositive) {
  LimitsConfig c;
  c.brake_decel_mps2 = 0.0;
  EXPECT_FALSE(Limiter::create(c));
  c.brake_decel_mps2 = kNan;
  EXPECT_FALSE(Limiter::create(c));
}

}  // namespace
