// The MotorLink contract (motor_link_contract_test.cpp) for ArcosLink over a pty and over TCP to
// the fake Pioneer, in lock-step on a SimClock (tests/hal/system/arcos_lockstep.hpp): simulated
// time, so no check depends on the host's load.
#include <gtest/gtest.h>

#include <memory>

#include "../system/arcos_lockstep.hpp"
#include "motor_link_contract.hpp"

namespace ff::hal::test {
namespace {

class ArcosRig final : public MotorLinkRig {
 public:
  explicit ArcosRig(Wire wire) : rig_(wire) {}
  MotorLink& link() override { return rig_.link(); }
  void advance(int ms) override { rig_.advance(ms); }
  double trueV() override { return rig_.fake().truth().v_mps; }
  double trueSetV() override { return rig_.fake().truth().v_set_mps; }  // held even if disabled
  double trueTheta() override { return rig_.fake().truth().theta_rad; }
  double trueX() override { return rig_.fake().truth().x_m; }
  bool trueEnabled() override { return rig_.fake().truth().motors_enabled; }
  void cutLink() override { rig_.freezeFake(true); }  // the robot hangs: SIPs stop
  void restoreLink() override { rig_.freezeFake(false); }

 private:
  ArcosSimRig rig_;
};

INSTANTIATE_TEST_SUITE_P(
    Arcos, MotorLinkContract,
    ::testing::Values(RigFactory{"ArcosLinkPty", [] { return std::unique_ptr<MotorLinkRig>(new ArcosRig(Wire::kPty)); }},
                      RigFactory{"ArcosLinkTcp", [] { return std::unique_ptr<MotorLinkRig>(new ArcosRig(Wire::kTcp)); }}),
    rigName);

}  // namespace
}  // namespace ff::hal::test
