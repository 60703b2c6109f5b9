#pragma once
// The MotorLink contract suite's fixture. The checks are in motor_link_contract_test.cpp; each
// backend file instantiates them with its rig (motor_link_contract_test.cpp: FakeMotorLink;
// motor_link_arcos_contract_test.cpp: ArcosLink over a pty and over TCP to the fake Pioneer, in
// lock-step on a SimClock; motor_link_can_contract_test.cpp: Cia402Link over a socketpair and
// over vcan to the CiA 402 drive fake). Test code.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "footfollow/hal/motor_link.hpp"

namespace ff::hal::test {

// What a contract test needs from a backend: the link, a way to let time pass, ground truth,
// and a way to cut and restore the link (robot silent / cable cut).
class MotorLinkRig {
 public:
  virtual ~MotorLinkRig() = default;
  virtual MotorLink& link() = 0;
  virtual void advance(int ms) = 0;
  virtual double trueV() = 0;       // actual forward speed, m/s
  virtual double trueSetV() = 0;    // setpoint the base would drive at, m/s (0 if disabled)
  virtual double trueTheta() = 0;   // continuous heading, rad
  virtual double trueX() = 0;
  virtual bool trueEnabled() = 0;
  virtual void cutLink() = 0;
  virtual void restoreLink() = 0;
  // Empty if the backend keeps the whole contract; else why a check is skipped.
  [[nodiscard]] virtual const char* knownGap() const { return ""; }
  // How many times longer than the contract's time a wait for an outcome may take: 1 for rigs on
  // a simulated clock (exact), more for rigs whose fake runs on its own thread in real time, so a
  // loaded machine cannot fail them (the outcome is still required, only later).
  [[nodiscard]] virtual int slack() const { return 1; }
};

struct RigFactory {
  const char* name;
  // nullptr: the backend is not available here (e.g. no vcan outside the kernel test).
  std::function<std::unique_ptr<MotorLinkRig>()> make;
};

class MotorLinkContract : public ::testing::TestWithParam<RigFactory> {
 protected:
  void SetUp() override {
    rig_ = GetParam().make();
    if (!rig_) GTEST_SKIP() << GetParam().name << " not available on this host";
  }
  MotorLink& link() { return rig_->link(); }
  // The control loop's pattern: send + poll every 20 ms.
  MotorState drive(WheelCommand c, int ms) {
    MotorState last{};
    for (int t = 0; t < ms; t += 20) {
      (void)link().send(c);
      if (auto s = link().poll()) last = *s;
      rig_->advance(20);
    }
    return last;
  }
  MotorState settle(int ms) {
    MotorState last{};
    for (int t = 0; t < ms; t += 10) {
      if (auto s = link().poll()) last = *s;
      rig_->advance(10);
    }
    return last;
  }
  // Polls like settle() until done() holds, for at most ms x the rig's slack; returns done().
  bool settleUntil(const std::function<bool()>& done, int ms) {
    for (int t = 0; t < ms * rig_->slack(); t += 10) {
      if (done()) return true;
      (void)link().poll();
      rig_->advance(10);
    }
    return done();
  }
  std::unique_ptr<MotorLinkRig> rig_;
};

inline std::string rigName(const ::testing::TestParamInfo<RigFactory>& i) { return i.param.name; }

}  // namespace ff::hal::test
