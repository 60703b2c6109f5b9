#include "footfollow/follow/state_machine.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <set>
#include <string>

namespace {
using namespace ff::follow;
using ff::Fault;

constexpr std::int64_t kTick = 33'333'333;  // 30 Hz

// A base that is fine and at rest.
BaseInputs okBase() {
  BaseInputs b;
  b.link_ok = true;
  b.battery_V = 12.5f;
  return b;
}

struct Harness {
  StateMachine m = *StateMachine::create(StateMachineConfig{});
  std::int64_t t = 0;
  Inputs in{};
  bool arm_was_high_ = false;
  Harness() { in.base = okBase(); }
  StepResult tick() {
    t += kTick;
    arm_was_high_ = in.op.arm;
    return m.step(in, t);
  }
  // A press: release first if the last tick saw the button high, so that this is a rising edge.
  StepResult pressArm() {
    if (arm_was_high_) {
      in.op.arm = false;
      (void)tick();
    }
    in.op.arm = true;
    StepResult r = tick();
    in.op.arm = false;
    return r;
  }
  void toStandby() {
    (void)tick();
    ASSERT_EQ(pressArm().state, State::kStandby);
  }
  void toFollow() {
    toStandby();
    in.vision.background_ready = true;
    in.vision.person_found = true;
    in.vision.person_consistent = true;
    for (int i = 0; i < 5; ++i) (void)tick();
    ASSERT_EQ(m.state(), State::kFollow);
    in.vision = VisionInputs{};
    in.vision.background_ready = true;
    setGood(true);
  }
  void setGood(bool good) {
    in.vision.feature_valid = good;
    in.vision.confidence = good ? 0.9f : 0.05f;
  }
  void toLost() {
    toFollow();
    setGood(false);
    for (int i = 0; i < 17; ++i) (void)tick();  // 17 ticks = 0.567 s > T = 0.5 s
    ASSERT_EQ(m.state(), State::kLost);
  }
};

TEST(StateMachine, StartsStoppedAndHolds) {
  Harness h;
  const StepResult r = h.tick();
  EXPECT_EQ(r.state, State::kStopped);
  EXPECT_EQ(r.stop_reason, Reason::kPowerOn);
  EXPECT_EQ(r.motion, Motion::kHold);
  EXPECT_FALSE(r.run_tracker);
}

TEST(StateMachine, RejectsBadConfig) {
  StateMachineConfig c;
  c.acquire_frames = 0;
  EXPECT_EQ(StateMachine::create(c).error(), Fault::kBadArgument);
  c = {};
  c.confidence_threshold = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(StateMachine::create(c).error(), Fault::kBadArgument);
  c = {};
  c.lost_after_ns = 0;
  EXPECT_EQ(StateMachine::create(c).error(), Fault::kBadArgument);
}

TEST(StateMachine, ArmGoesToStandbyWithReason) {
  Harness h;
  (void)h.tick();
  const StepResult r = h.pressArm();
  EXPECT_EQ(r.state, State::kStandby);
  EXPECT_TRUE(r.transitioned);
  EXPECT_EQ(r.last.from, State::kStopped);
  EXPECT_EQ(r.last.to, State::kStandby);
  EXPECT_EQ(r.last.reason, Reason::kArmed);
  EXPECT_EQ(r.last.t_ns, h.t);
  EXPECT_EQ(r.motion, Motion::kHold);
  EXPECT_TRUE(r.learn_background);
}

TEST(StateMachine, ArmRefusedUnlessAtRestWithZeroCommand) {
  Harness h;
  (void)h.tick();
  h.in.command_zero = false;
  EXPECT_EQ(h.pressArm().event, Event::kArmRefusedMoving);
  EXPECT_EQ(h.m.state(), State::kStopped);
  h.in.command_zero = true;
  h.in.base.v_mps = 0.1f;  // still rolling
  EXPECT_EQ(h.pressArm().event, Event::kArmRefusedMoving);
  h.in.base.v_mps = 0.0f;
  h.in.base.w_radps = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(h.pressArm().event, Event::kArmRefusedMoving);
  h.in.base.w_radps = 0.0f;
  EXPECT_EQ(h.pressArm().state, State::kStandby);
}

TEST(StateMachine, ArmRefusedWhileAFaultIsActive) {
  auto check = [](auto set) {
    Harness h;
    (void)h.tick();
    set(h.in);
    const StepResult r = h.pressArm();
    EXPECT_EQ(r.event, Event::kArmRefusedFault);
    EXPECT_EQ(r.state, State::kStopped);
  };
  check([](Inputs& i) { i.base.estop = true; });
  check([](Inputs& i) { i.base.link_ok = false; });
  check([](Inputs& i) { i.base.bumper = true; });
  check([](Inputs& i) { i.base.stall = true; });
  check([](Inputs& i) { i.base.battery_V = 10.5f; });
  check([](Inputs& i) { i.base.battery_V = std::numeric_limits<float>::quiet_NaN(); });
  check([](Inputs& i) { i.op.stop = true; });
}

TEST(StateMachine, StandbyToAcquireNeedsTheBackground) {
  Harness h;
  h.toStandby();
  h.in.vision.person_found = true;
  EXPECT_EQ(h.tick().state, State::kStandby);  // background not ready yet
  h.in.vision.background_ready = true;
  const StepResult r = h.tick();
  EXPECT_EQ(r.state, State::kAcquire);
  EXPECT_EQ(r.last.reason, Reason::kPersonDetected);
  EXPECT_EQ(r.motion, Motion::kHold);
  EXPECT_TRUE(r.run_acquisition);
}

TEST(StateMachine, AcquireNeedsKConsistentFrames) {
  Harness h;
  h.toStandby();
  h.in.vision.background_ready = true;
  h.in.vision.person_found = true;
  (void)h.tick();  // 1 (detection in STANDBY counts)
  h.in.vision.person_consistent = true;
  (void)h.tick();  // 2
  (void)h.tick();  // 3
  h.in.vision.person_consistent = false;
  EXPECT_EQ(h.tick().state, State::kAcquire);  // jumped: count restarts at 1
  h.in.vision.person_consistent = true;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(h.tick().state, State::kAcquire);  // 2, 3, 4
  const StepResult r = h.tick();  // 5 = K
  EXPECT_EQ(r.state, State::kFollow);
  EXPECT_EQ(r.last.from, State::kAcquire);
  EXPECT_EQ(r.last.reason, Reason::kAcquired);
  EXPECT_NE(r.motion, Motion::kServo);  // the acquisition frame has no tracked feature yet
  EXPECT_TRUE(r.run_tracker);
}

TEST(StateMachine, AcquireAbortsWhenTheCandidateVanishes) {
  Harness h;
  h.toStandby();
  h.in.vision.background_ready = true;
  h.in.vision.person_found = true;
  (void)h.tick();
  h.in.vision.person_found = false;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(h.tick().state, State::kAcquire);
  const StepResult r = h.tick();
  EXPECT_EQ(r.state, State::kStandby);
  EXPECT_EQ(r.last.reason, Reason::kAcquireAborted);
}

TEST(StateMachine, FollowServosAndRidesOutShortDips) {
  Harness h;
  h.toFollow();
  EXPECT_EQ(h.tick().motion, Motion::kServo);
  h.setGood(false);
  for (int i = 0; i < 10; ++i) {  // 0.33 s < T
    const StepResult r = h.tick();
    EXPECT_EQ(r.state, State::kFollow);
    EXPECT_EQ(r.motion, Motion::kRampDown);  // in doubt: slow down
  }
  h.setGood(true);
  EXPECT_EQ(h.tick().motion, Motion::kServo);
  // A valid feature with confidence below threshold is doubt too; NaN confidence counts as 0.
  h.in.vision.confidence = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(h.tick().motion, Motion::kRampDown);
}

TEST(StateMachine, FollowToLostAfterT) {
  Harness h;
  h.toFollow();
  h.setGood(false);
  StepResult r;
  int ticks = 0;
  do {
    r = h.tick();
    ++ticks;
  } while (r.state == State::kFollow && ticks < 100);
  EXPECT_EQ(r.state, State::kLost);
  EXPECT_EQ(r.last.reason, Reason::kConfidenceLow);
  EXPECT_EQ(ticks, 17);  // first low frame at tick 1; > 0.5 s later at tick 17
  EXPECT_EQ(r.motion, Motion::kRampDown);
  EXPECT_EQ(faultOf(r.last.reason), Fault::kTrackLost);
}

TEST(StateMachine, LostReacquiresAfterMConfirmationsNearThePrediction) {
  Harness h;
  h.toLost();
  h.setGood(true);
  h.in.vision.near_prediction = false;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(h.tick().state, State::kLost);  // good but elsewhere
  h.in.vision.near_prediction = true;
  for (int i = 0; i < 4; ++i) EXPECT_EQ(h.tick().state, State::kLost);
  h.setGood(false);  // a break resets the count
  EXPECT_EQ(h.tick().state, State::kLost);
  h.setGood(true);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(h.tick().state, State::kLost);
  const StepResult r = h.tick();
  EXPECT_EQ(r.state, State::kFollow);
  EXPECT_EQ(r.last.reason, Reason::kReacquired);
  EXPECT_EQ(r.motion, Motion::kServo);
}

TEST(StateMachine, LostSearchTimeoutStopsLatched) {
  Harness h;
  h.toLost();
  StepResult r;
  int ticks = 0;
  do {
    r = h.tick();
    ++ticks;
  } while (r.state == State::kLost && ticks < 1000);
  EXPECT_EQ(r.state, State::kStopped);
  EXPECT_EQ(r.stop_reason, Reason::kSearchTimeout);
  EXPECT_EQ(faultOf(r.stop_reason), Fault::kSearchTimeout);
  EXPECT_NEAR(ticks * kTick * 1e-9, 10.0, 0.05);
  // The person comes back: nothing restarts.
  h.setGood(true);
  h.in.vision.near_prediction = true;
  h.in.vision.person_found = true;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(h.tick().state, State::kStopped);
}

TEST(StateMachine, SearchRotationOnlyOnceStoppedAndThenKept) {
  StateMachineConfig c;
  c.search_rotation = true;
  Harness h;
  h.m = *StateMachine::create(c);
  h.toFollow();
  h.in.command_zero = false;  // the robot was driving
  h.setGood(false);
  for (int i = 0; i < 17; ++i) (void)h.tick();
  ASSERT_EQ(h.m.state(), State::kLost);
  h.in.command_zero = false;
  EXPECT_EQ(h.tick().motion, Motion::kRampDown);
  h.in.command_zero = true;
  EXPECT_EQ(h.tick().motion, Motion::kSearch);
  h.in.command_zero = false;  // now turning
  EXPECT_EQ(h.tick().motion, Motion::kSearch);
}

struct FaultCase {
  const char* name;
  void (*set)(Inputs&);
  void (*clear)(Inputs&);
  Reason reason;
  Fault fault;
};

const FaultCase kFaults[] = {
    {"estop", [](Inputs& i) { i.base.estop = true; }, [](Inputs& i) { i.base.estop = false; }, Reason::kEStop, Fault::kEStop},
    {"link", [](Inputs& i) { i.base.link_ok = false; }, [](Inputs& i) { i.base.link_ok = true; }, Reason::kLinkLost,
     Fault::kLinkLost},
    {"bumper", [](Inputs& i) { i.base.bumper = true; }, [](Inputs& i) { i.base.bumper = false; }, Reason::kBumper,
     Fault::kBumperOrStall},
    {"stall", [](Inputs& i) { i.base.stall = true; }, [](Inputs& i) { i.base.stall = false; }, Reason::kStall,
     Fault::kBumperOrStall},
    {"operator", [](Inputs& i) { i.op.stop = true; }, [](Inputs& i) { i.op.stop = false; }, Reason::kOperatorStop,
     Fault::kShutdown},
};

TEST(StateMachine, EveryFaultStopsFromEveryStateAndNeverRestartsByItself) {
  for (const FaultCase& fc : kFaults) {
    for (State from : {State::kStandby, State::kAcquire, State::kFollow, State::kLost}) {
      Harness h;
      switch (from) {
        case State::kStandby: h.toStandby(); break;
        case State::kAcquire:
          h.toStandby();
          h.in.vision.background_ready = true;
          h.in.vision.person_found = true;
          (void)h.tick();
          break;
        case State::kFollow: h.toFollow(); break;
        default: h.toLost(); break;
      }
      ASSERT_EQ(h.m.state(), from) << fc.name;
      h.in.op.arm = true;  // arm held high from before the fault (ignored while running)
      (void)h.tick();
      fc.set(h.in);
      const StepResult r = h.tick();
      EXPECT_EQ(r.state, State::kStopped) << fc.name << " from " << stateName(from);
      EXPECT_EQ(r.stop_reason, fc.reason) << fc.name;
      EXPECT_EQ(r.last.from, from);
      EXPECT_EQ(r.motion, Motion::kHold);
      EXPECT_EQ(faultOf(r.stop_reason), fc.fault);
      // An arm press while the fault is active is refused and not remembered.
      h.in.op.arm = false;
      (void)h.tick();
      h.in.op.arm = true;
      EXPECT_EQ(h.tick().event, Event::kArmRefusedFault) << fc.name;
      // The fault clears, the person is perfectly visible, arm is still held high: STOPPED.
      fc.clear(h.in);
      h.in.vision.person_found = true;
      h.setGood(true);
      for (int i = 0; i < 300; ++i) {
        const StepResult s = h.tick();
        ASSERT_EQ(s.state, State::kStopped) << fc.name;
        ASSERT_EQ(s.stop_reason, fc.reason) << fc.name;  // latched: the first reason stays
        ASSERT_EQ(s.motion, Motion::kHold);
      }
      // Only a fresh arm press (rising edge) re-arms.
      h.in.op.arm = false;
      (void)h.tick();
      const StepResult a = h.pressArm();
      EXPECT_EQ(a.state, State::kStandby) << fc.name << " event " << eventName(a.event);
    }
  }
}

TEST(StateMachine, LowBatteryIsDebounced) {
  Harness h;
  h.toFollow();
  h.in.base.battery_V = 10.8f;
  int ticks = 0;
  StepResult r;
  do {
    r = h.tick();
    ++ticks;
  } while (r.state == State::kFollow && ticks < 200);
  EXPECT_EQ(r.stop_reason, Reason::kLowBattery);
  EXPECT_EQ(faultOf(r.stop_reason), Fault::kLowBattery);
  EXPECT_NEAR(ticks * kTick * 1e-9, 2.0, 0.1);
  // A short sag does not stop.
  Harness g;
  g.toFollow();
  g.in.base.battery_V = 10.8f;
  for (int i = 0; i < 30; ++i) (void)g.tick();
  g.in.base.battery_V = 12.4f;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(g.tick().state, State::kFollow);
}

TEST(StateMachine, FaultPriorityIsDeterministic) {
  Harness h;
  h.toFollow();
  h.in.base.bumper = true;
  h.in.base.link_ok = false;
  h.in.base.estop = true;
  h.in.op.stop = true;
  EXPECT_EQ(h.tick().stop_reason, Reason::kEStop);
  Harness g;
  g.toFollow();
  g.in.base.bumper = true;
  g.in.base.link_ok = false;
  EXPECT_EQ(g.tick().stop_reason, Reason::kLinkLost);
}

TEST(StateMachine, TimeGoingBackwardsStops) {
  Harness h;
  h.toFollow();
  const StepResult r = h.m.step(h.in, h.t - 1);
  EXPECT_EQ(r.state, State::kStopped);
  EXPECT_EQ(r.stop_reason, Reason::kBadInput);
}

TEST(StateMachine, ArmWhileRunningIsIgnored) {
  Harness h;
  h.toFollow();
  const StepResult r = h.pressArm();
  EXPECT_EQ(r.event, Event::kArmIgnored);
  EXPECT_EQ(r.state, State::kFollow);
}

TEST(StateMachine, NamesAreDistinct) {
  std::set<std::string> names;
  for (int i = 0; i <= 15; ++i) {
    const std::string n = reasonName(static_cast<Reason>(i));
    EXPECT_NE(n, "unknown") << i;
    names.insert(n);
  }
  EXPECT_EQ(names.size(), 16u);
  EXPECT_STREQ(reasonName(static_cast<Reason>(99)), "unknown");
  for (int i = 0; i <= 4; ++i) EXPECT_STRNE(stateName(static_cast<State>(i)), "unknown");
  for (int i = 0; i <= 3; ++i) EXPECT_STRNE(eventName(static_cast<Event>(i)), "unknown");
  for (int i = 0; i <= 3; ++i) EXPECT_STRNE(motionName(static_cast<Motion>(i)), "unknown");
}

// A long pseudo-random run through every state, every transition and every event, hashed field by
// field: the step's decisions must not change by accident (a refactor shows here). The run is
// checked to reach every state, motion and event, so the hash covers them all.
struct Mix {
  std::uint64_t s;
  std::uint32_t next() {
    s += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = s;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return static_cast<std::uint32_t>((z ^ (z >> 31)) >> 32);
  }
  bool chance(std::uint32_t per_mille) { return next() % 1000 < per_mille; }
};

std::uint64_t fnvAdd(std::uint64_t h, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xFF)) * 0x100000001B3ULL;
  return h;
}

// One step's inputs: a "regime" (person present, tracking good or bad) holds for a while, faults
// and operator actions are rare, time sometimes stalls or runs backwards.
Inputs randomInputs(Mix& r, int regime, bool arm_level) {
  Inputs in;
  in.base = okBase();
  in.op.arm = arm_level;
  in.vision.background_ready = regime != 0 || r.chance(300);
  in.vision.person_found = regime >= 1 && r.chance(regime == 1 ? 900 : 600);
  in.vision.person_consistent = r.chance(regime == 1 ? 950 : 500);
  in.vision.feature_valid = r.chance(regime == 2 ? 980 : 300);
  in.vision.confidence = regime == 2 ? 0.2f + 0.8f * static_cast<float>(r.next() % 1000) / 1000.0f
                                     : 0.4f * static_cast<float>(r.next() % 1000) / 1000.0f;
  if (r.chance(5)) in.vision.confidence = std::numeric_limits<float>::quiet_NaN();
  in.vision.near_prediction = r.chance(regime == 3 ? 950 : 400);
  in.command_zero = r.chance(850);
  in.base.v_mps = r.chance(900) ? 0.0f : 0.1f;
  in.base.w_radps = r.chance(950) ? 0.01f : -0.2f;
  in.base.battery_V = r.chance(990) ? 12.5f : 10.5f;
  in.base.link_ok = !r.chance(3);
  in.base.bumper = r.chance(2);
  in.base.stall = r.chance(2);
  in.base.estop = r.chance(2);
  in.op.stop = r.chance(3);
  return in;
}

std::uint64_t goldenRun(const StateMachineConfig& c, std::uint64_t seed, std::set<int>& seen) {
  StateMachine m = *StateMachine::create(c);
  Mix r{seed};
  std::uint64_t h = 0xCBF29CE484222325ULL;
  std::int64_t t = 0;
  int regime = 0;
  bool arm = false;
  for (int i = 0; i < 20000; ++i) {
    if (r.chance(20)) regime = static_cast<int>(r.next() % 4);
    if (r.chance(m.state() == State::kStopped ? 200 : 10)) arm = !arm;
    const Inputs in = randomInputs(r, regime, arm);
    const std::uint32_t dt = r.next() % 1000;
    t += dt < 3 ? -kTick : dt < 6 ? 0 : kTick;
    const StepResult o = m.step(in, t);
    seen.insert(static_cast<int>(o.state));
    seen.insert(10 + static_cast<int>(o.motion));
    seen.insert(20 + static_cast<int>(o.event));
    if (o.transitioned) seen.insert(100 + static_cast<int>(o.last.reason));
    h = fnvAdd(h, static_cast<std::uint64_t>(o.state) | static_cast<std::uint64_t>(o.motion) << 8 |
                      static_cast<std::uint64_t>(o.transitioned) << 16 | static_cast<std::uint64_t>(o.event) << 24 |
                      static_cast<std::uint64_t>(o.stop_reason) << 32 | static_cast<std::uint64_t>(o.learn_background) << 48 |
                      static_cast<std::uint64_t>(o.run_acquisition) << 49 | static_cast<std::uint64_t>(o.run_tracker) << 50);
    h = fnvAdd(h, static_cast<std::uint64_t>(o.last.from) | static_cast<std::uint64_t>(o.last.to) << 8 |
                      static_cast<std::uint64_t>(o.last.reason) << 16);
    h = fnvAdd(h, static_cast<std::uint64_t>(o.last.t_ns));
    h = fnvAdd(h, static_cast<std::uint64_t>(m.stopReason()));
  }
  return h;
}

TEST(StateMachine, RandomRunMatchesTheRecordedHash) {
  StateMachineConfig quick;
  quick.acquire_frames = 1;  // STANDBY -> ACQUIRE -> FOLLOW in one step
  quick.reacquire_frames = 2;
  quick.search_rotation = true;
  quick.search_timeout_ns = 3'000'000'000;
  quick.low_battery_hold_ns = 0;
  StateMachineConfig slow;
  slow.lost_after_ns = 100'000'000;
  slow.acquire_miss_frames = 0;
  const StateMachineConfig configs[] = {StateMachineConfig{}, quick, slow};
  const std::uint64_t want[] = {0xffb089fa0ef7f627ULL, 0xd5c4ff2b182011e0ULL, 0x0e9e84200ef0c709ULL};
  std::set<int> seen;
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t h = goldenRun(configs[k], 7 + static_cast<std::uint64_t>(k), seen);
    EXPECT_EQ(h, want[k]) << "config " << k << ": now 0x" << std::hex << h;
  }
  for (int s = 0; s <= 4; ++s) EXPECT_TRUE(seen.count(s)) << "state " << s;
  for (int mo = 0; mo <= 3; ++mo) EXPECT_TRUE(seen.count(10 + mo)) << "motion " << mo;
  for (int e = 0; e <= 3; ++e) EXPECT_TRUE(seen.count(20 + e)) << "event " << e;
  for (int reason = 2; reason <= 15; ++reason) EXPECT_TRUE(seen.count(100 + reason)) << "reason " << reason;
}

}  // namespace
