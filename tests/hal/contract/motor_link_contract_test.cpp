// MotorLink contract: the checks every MotorLink keeps, run against every backend (the rigs are
// instantiated beside: FakeMotorLink here, ArcosLink in motor_link_arcos_contract_test.cpp,
// Cia402Link in motor_link_can_contract_test.cpp). The contract: fails before open, opens with
// motors disabled and reports state, a setpoint moves the base only once enabled, a non-finite
// command is refused and zero sent, stopNow, close, link loss reported, no motion restarts on its
// own after a loss.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "footfollow/hal/sim/fake_motor_link.hpp"
#include "motor_link_contract.hpp"

namespace ff::hal::test {

TEST_P(MotorLinkContract, EverythingFailsBeforeOpen) {
  EXPECT_EQ(link().send({0.1f, 0.0f}).error(), Fault::kLinkLost);
  EXPECT_EQ(link().enableMotors(true).error(), Fault::kLinkLost);
  EXPECT_EQ(link().poll().error(), Fault::kLinkLost);
  link().stopNow();  // harmless
}

TEST_P(MotorLinkContract, OpenStartsWithMotorsDisabledAndReportsStatus) {
  ASSERT_TRUE(link().open());
  const MotorState s = settle(300);
  EXPECT_GE(s.packets, 1u);
  EXPECT_FALSE(s.motors_enabled);
  EXPECT_FALSE(rig_->trueEnabled());
  EXPECT_GT(s.battery_V, 10.0f);
}

TEST_P(MotorLinkContract, SetpointsWithMotorsDisabledDoNotMove) {
  ASSERT_TRUE(link().open());
  drive({0.2f, 0.0f}, 600);
  EXPECT_EQ(rig_->trueV(), 0.0);
}

TEST_P(MotorLinkContract, EnableAndDriveForwardOdometryFollows) {
  ASSERT_TRUE(link().open());
  ASSERT_TRUE(link().enableMotors(true));
  const MotorState s = drive({0.2f, 0.0f}, 1600);
  EXPECT_TRUE(s.motors_enabled);
  EXPECT_NEAR(rig_->trueV(), 0.2, 1e-3);
  EXPECT_NEAR(s.v_mps, 0.2f, 0.03f);
  EXPECT_GT(s.x_m, 0.1);
  EXPECT_NEAR(s.x_m, rig_->trueX(), 0.2 * 0.3 + 0.005);  // status age + polling slack
}

TEST_P(MotorLinkContract, PositiveYawRateTurnsCounterClockwise) {
  ASSERT_TRUE(link().open());
  ASSERT_TRUE(link().enableMotors(true));
  const MotorState s = drive({0.0f, 0.4f}, 1500);
  EXPECT_GT(rig_->trueTheta(), 0.1);
  EXPECT_GT(s.theta_rad, 0.1);
  EXPECT_GT(s.w_radps, 0.2f);
}

TEST_P(MotorLinkContract, NanIsRefusedAndZeroesTheSetpoint) {
  ASSERT_TRUE(link().open());
  ASSERT_TRUE(link().enableMotors(true));
  drive({0.2f, 0.0f}, 400);
  EXPECT_GT(rig_->trueSetV(), 0.1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(link().send({nan, 0.0f}).error(), Fault::kBadArgument);
  EXPECT_EQ(link().send({0.1f, std::numeric_limits<float>::infinity()}).error(), Fault::kBadArgument);
  EXPECT_TRUE(settleUntil([&] { return rig_->trueSetV() == 0.0; }, 150)) << rig_->trueSetV();
  EXPECT_TRUE(settleUntil([&] { return rig_->trueV() == 0.0; }, 1200)) << rig_->trueV();
}

TEST_P(MotorLinkContract, StopNowZeroesTheSetpointAtOnce) {
  ASSERT_TRUE(link().open());
  ASSERT_TRUE(link().enableMotors(true));
  drive({0.25f, 0.2f}, 500);
  link().stopNow();
  // STOP is written at once; the margin covers the fake's servicing (exact on a simulated clock).
  EXPECT_TRUE(settleUntil([&] { return rig_->trueSetV() == 0.0; }, 100)) << rig_->trueSetV();
  EXPECT_TRUE(settleUntil([&] { return rig_->trueV() == 0.0; }, 1500)) << rig_->trueV();
}

TEST_P(MotorLinkContract, DisablingMotorsStopsThem) {
  ASSERT_TRUE(link().open());
  ASSERT_TRUE(link().enableMotors(true));
  drive({0.2f, 0.0f}, 500);
  ASSERT_TRUE(link().enableMotors(false));
  EXPECT_TRUE(settleUntil(
      [&] {
        auto p = link().poll();
        return p && !p->motors_enabled && rig_->trueV() == 0.0;
      },
      1200))
      << rig_->trueV();
}

TEST_P(MotorLinkContract, RepeatedEnableCallsEndInTheLastState) {
  ASSERT_TRUE(link().open());
  for (int i = 0; i < 21; ++i) ASSERT_TRUE(link().enableMotors(i % 2 == 0));  // ends with true
  EXPECT_TRUE(settle(400).motors_enabled);
  EXPECT_TRUE(rig_->trueEnabled());
}

TEST_P(MotorLinkContract, StatusPacketsAndTimesAdvance) {
  ASSERT_TRUE(link().open());
  const MotorState a = settle(300);
  const MotorState b = settle(300);
  EXPECT_GT(b.packets, a.packets);
  EXPECT_GT(b.t_rx_ns, a.t_rx_ns);
}

TEST_P(MotorLinkContract, CloseThenEverythingFailsAndReopenWorks) {
  ASSERT_TRUE(link().open());
  ASSERT_TRUE(link().enableMotors(true));
  drive({0.1f, 0.0f}, 200);
  link().close();
  EXPECT_FALSE(link().send({0.1f, 0.0f}).has_value());
  EXPECT_FALSE(link().poll().has_value());
  rig_->advance(30);  // a threaded device fake may take a moment to act on the last frames
  EXPECT_FALSE(rig_->trueEnabled());
  ASSERT_TRUE(link().open());
  EXPECT_FALSE(settle(300).motors_enabled);
}

TEST_P(MotorLinkContract, LinkLossIsReportedAndMotionNeverRestartsOnItsOwn) {
  if (*rig_->knownGap() != '\0') GTEST_SKIP() << rig_->knownGap();
  ASSERT_TRUE(link().open());
  ASSERT_TRUE(link().enableMotors(true));
  drive({0.2f, 0.0f}, 600);
  ASSERT_GT(rig_->trueSetV(), 0.1);
  rig_->cutLink();
  bool lost = false;
  for (int t = 0; t < 2000 && !lost; t += 20) {
    (void)link().send({0.2f, 0.0f});
    auto r = link().poll();
    lost = !r && (r.error() == Fault::kLinkLost || r.error() == Fault::kIo);
    rig_->advance(20);
  }
  ASSERT_TRUE(lost) << "link loss not reported within 2 s";
  EXPECT_FALSE(link().send({0.2f, 0.0f}).has_value());
  rig_->restoreLink();
  settle(3000);  // the control loop keeps polling; nobody sends or enables
  EXPECT_EQ(rig_->trueSetV(), 0.0);
  EXPECT_EQ(rig_->trueV(), 0.0);
}

class FakeRig final : public MotorLinkRig {
 public:
  MotorLink& link() override { return link_; }
  void advance(int ms) override { link_.advance(std::int64_t{ms} * 1'000'000); }
  double trueV() override { return link_.trueV(); }
  double trueSetV() override { return link_.motorsEnabled() ? link_.setpoint().v_mps : 0.0; }
  double trueTheta() override { return link_.trueTheta(); }
  double trueX() override { return link_.trueX(); }
  bool trueEnabled() override { return link_.motorsEnabled(); }
  void cutLink() override { link_.setLinkDown(true); }
  void restoreLink() override { link_.setLinkDown(false); }

 private:
  sim::FakeMotorLink link_;
};

INSTANTIATE_TEST_SUITE_P(Fake, MotorLinkContract,
                         ::testing::Values(RigFactory{"FakeMotorLink", [] { return std::unique_ptr<MotorLinkRig>(new FakeRig()); }}),
                         rigName);

}  // namespace ff::hal::test
