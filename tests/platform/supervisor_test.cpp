// Supervisor: each stop condition, the latch, no automatic restart, and the re-arm rules.
#include <gtest/gtest.h>

#include "footfollow/platform/supervisor.hpp"

namespace ff::platform {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class SupervisorTest : public ::testing::Test {
 protected:
  // An all-clear tick k on the 20 ms grid.
  TickInputs ok(int k) const {
    TickInputs in;
    in.t_scheduled_ns = k * 20 * kMs;
    in.t_wake_ns = in.t_scheduled_ns + 100'000;
    in.t_last_status_ns = in.t_wake_ns - 50 * kMs;
    in.t_last_output_ns = in.t_wake_ns - 30 * kMs;
    in.last_step_ns = 10 * kMs;
    in.mode = FollowMode::kFollow;
    in.t_last_light_ns = in.t_wake_ns - 50 * kMs;
    return in;
  }
  SupervisorConfig cfg_;
  Supervisor sup_{cfg_};
};

TEST_F(SupervisorTest, AllClearRuns) {
  for (int k = 1; k < 100; ++k) EXPECT_EQ(sup_.evaluate(ok(k)), Fault::kNone) << k;
  EXPECT_FALSE(sup_.stopped());
}

struct Case {
  const char* name;
  void (*mutate)(TickInputs&);
  Fault expect;
};

TEST_F(SupervisorTest, EachConditionStopsInTheSameTick) {
  const Case cases[] = {
      {"shutdown", [](TickInputs& i) { i.shutdown = true; }, Fault::kShutdown},
      {"late tick", [](TickInputs& i) { i.t_wake_ns = i.t_scheduled_ns + 6 * kMs; }, Fault::kTickJitter},
      {"early tick", [](TickInputs& i) { i.t_wake_ns = i.t_scheduled_ns - 1; }, Fault::kTickJitter},
      {"link error", [](TickInputs& i) { i.link_error = true; }, Fault::kLinkLost},
      {"status silent", [](TickInputs& i) { i.t_last_status_ns = i.t_wake_ns - 301 * kMs; }, Fault::kLinkLost},
      {"estop", [](TickInputs& i) { i.estop = true; }, Fault::kEStop},
      {"bumper", [](TickInputs& i) { i.bumper_or_stall = true; }, Fault::kBumperOrStall},
      {"no frame", [](TickInputs& i) { i.t_last_output_ns = i.t_wake_ns - 201 * kMs; }, Fault::kFrameTimeout},
      {"overrun", [](TickInputs& i) { i.last_step_ns = 41 * kMs; }, Fault::kOverrun},
      {"light failed", [](TickInputs& i) { i.light_failed = true; }, Fault::kLightSensor},
      {"light silent", [](TickInputs& i) { i.t_last_light_ns = i.t_wake_ns - 1001 * kMs; }, Fault::kLightSensor},
      {"internal error", [](TickInputs& i) { i.internal_errors = 0x4u; }, Fault::kInternal},
      {"target lost", [](TickInputs& i) { i.mode = FollowMode::kLost; }, Fault::kTrackLost},
      {"firmware stop", [](TickInputs& i) { i.mode = FollowMode::kStopped; i.firmware_fault = Fault::kLowBattery; },
       Fault::kLowBattery},
  };
  for (const Case& c : cases) {
    Supervisor s(cfg_);
    for (int k = 1; k <= 5; ++k) ASSERT_EQ(s.evaluate(ok(k)), Fault::kNone) << c.name;
    TickInputs bad = ok(6);
    c.mutate(bad);
    EXPECT_EQ(s.evaluate(bad), c.expect) << c.name;
    EXPECT_TRUE(s.stopped()) << c.name;
  }
}

TEST_F(SupervisorTest, BoundariesAreInclusive) {
  TickInputs in = ok(1);
  in.t_last_output_ns = in.t_wake_ns - 200 * kMs;  // exactly T_frame: still fine
  in.last_step_ns = 40 * kMs;                       // exactly the budget: fine
  in.t_last_status_ns = in.t_wake_ns - 300 * kMs;
  in.t_wake_ns = in.t_scheduled_ns + 5 * kMs;       // exactly the tolerance
  in.t_last_output_ns = in.t_wake_ns - 200 * kMs;
  in.t_last_status_ns = in.t_wake_ns - 300 * kMs;
  EXPECT_EQ(sup_.evaluate(in), Fault::kNone);
}

TEST_F(SupervisorTest, MissingTickStops) {
  EXPECT_EQ(sup_.evaluate(ok(1)), Fault::kNone);
  EXPECT_EQ(sup_.evaluate(ok(2)), Fault::kNone);
  EXPECT_EQ(sup_.evaluate(ok(4)), Fault::kTickJitter);  // tick 3 never ran
}

TEST_F(SupervisorTest, LightIsIgnoredWhenNotRequired) {
  cfg_.light_required = false;
  Supervisor s(cfg_);
  TickInputs in = ok(1);
  in.light_failed = true;
  EXPECT_EQ(s.evaluate(in), Fault::kNone);
}

TEST_F(SupervisorTest, StopIsLatchedAndNeverClearsByItself) {
  for (int k = 1; k <= 3; ++k) (void)sup_.evaluate(ok(k));
  TickInputs bad = ok(4);
  bad.link_error = true;
  EXPECT_EQ(sup_.evaluate(bad), Fault::kLinkLost);
  // The link comes back: the latch holds, tick after tick.
  for (int k = 5; k < 500; ++k) ASSERT_EQ(sup_.evaluate(ok(k)), Fault::kLinkLost) << k;
  EXPECT_EQ(sup_.lastCondition(), Fault::kNone);
}

TEST_F(SupervisorTest, FirstReasonWinsAndIsKept) {
  (void)sup_.evaluate(ok(1));
  TickInputs a = ok(2);
  a.mode = FollowMode::kLost;
  EXPECT_EQ(sup_.evaluate(a), Fault::kTrackLost);
  TickInputs b = ok(3);
  b.link_error = true;
  EXPECT_EQ(sup_.evaluate(b), Fault::kTrackLost);
}

TEST_F(SupervisorTest, RearmRules) {
  (void)sup_.evaluate(ok(1));
  TickInputs bad = ok(2);
  bad.link_error = true;
  (void)sup_.evaluate(bad);
  TickInputs still = ok(3);
  still.link_error = true;
  (void)sup_.evaluate(still);  // still broken
  auto r = sup_.rearm(true);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), Fault::kLinkLost) << "re-arm must be refused while the condition holds";
  (void)sup_.evaluate(ok(4));  // tick 4: clear
  auto nz = sup_.rearm(false);
  ASSERT_FALSE(nz.has_value());
  EXPECT_EQ(nz.error(), Fault::kBadArgument) << "re-arm must be refused while the command is not zero";
  EXPECT_TRUE(sup_.stopped());
  EXPECT_TRUE(sup_.rearm(true).has_value());
  EXPECT_FALSE(sup_.stopped());
  EXPECT_EQ(sup_.evaluate(ok(5)), Fault::kNone);
}

TEST_F(SupervisorTest, InternalErrorsLatchAndBlockRearmWhileSet) {
  for (int k = 1; k <= 3; ++k) ASSERT_EQ(sup_.evaluate(ok(k)), Fault::kNone);
  // A "cannot happen" bit in the firmware output (sticky there): stop in the same tick.
  for (int k = 4; k < 50; ++k) {
    TickInputs in = ok(k);
    in.internal_errors = 0x1u;
    ASSERT_EQ(sup_.evaluate(in), Fault::kInternal) << k;
    ASSERT_EQ(sup_.lastCondition(), Fault::kInternal) << k;
    const auto r = sup_.rearm(true);
    ASSERT_FALSE(r.has_value()) << "re-arm accepted with internal errors set, tick " << k;
    EXPECT_EQ(r.error(), Fault::kInternal);
    ASSERT_TRUE(sup_.stopped());
  }
  // Any bit counts, and it outranks a lost target.
  TickInputs hi = ok(50);
  hi.internal_errors = 0x80000000u;
  hi.mode = FollowMode::kLost;
  EXPECT_EQ(sup_.check(hi), Fault::kInternal);
  EXPECT_FALSE(sup_.rearm(true).has_value());
  EXPECT_EQ(sup_.reason(), Fault::kInternal);
  // Only once the bits are gone (a re-initialised firmware) is the re-arm accepted.
  EXPECT_EQ(sup_.evaluate(ok(51)), Fault::kInternal);  // the latch holds by itself
  EXPECT_TRUE(sup_.rearm(true).has_value());
  EXPECT_EQ(sup_.evaluate(ok(52)), Fault::kNone);
}

TEST_F(SupervisorTest, ShutdownIsFinal) {
  TickInputs in = ok(1);
  in.shutdown = true;
  (void)sup_.evaluate(in);
  (void)sup_.evaluate(ok(2));
  EXPECT_FALSE(sup_.rearm(true).has_value());
  EXPECT_EQ(sup_.reason(), Fault::kShutdown);
}

}  // namespace
}  // namespace ff::platform
