#pragma once
// In-process MotorLink with no wire, for unit tests of the platform. It keeps the MotorLink
// contract of ArcosLink: fails before open() and after close() (Fault::kLinkLost), a NaN
// command is refused (Fault::kBadArgument) and zeroes the setpoint, motors start disabled and
// ignore setpoints until enableMotors(true), stopNow() zeroes the setpoint. The robot is a
// unicycle with acceleration limits, advanced by advance(dt_ns) or, if a Clock is given, to
// clock.now_ns() on every poll(). Fault injection: setLinkDown(), failNext(), bumpers, e-stop.
// Thread: one. Deterministic: yes. No allocation.
#include <cstdint>

#include "footfollow/hal/clock.hpp"
#include "footfollow/hal/motor_link.hpp"

namespace ff::hal::sim {

struct FakeMotorLinkConfig {
  double accel_mps2 = 0.3, decel_mps2 = 0.3;      // the fake Pioneer's defaults
  double rot_accel_radps2 = 1.745, rot_decel_radps2 = 1.745;
  double v_max_mps = 0.75, w_max_radps = 1.745;
  std::int64_t status_period_ns = 100'000'000;    // a new status every 100 ms, like SIPs
  float battery_V = 12.6f;
};

class FakeMotorLink final : public MotorLink {
 public:
  explicit FakeMotorLink(const FakeMotorLinkConfig& cfg = {}, const Clock* clock = nullptr) noexcept
      : cfg_(cfg), clock_(clock) {}

  [[nodiscard]] Status open() override;
  [[nodiscard]] Status enableMotors(bool on) override;
  [[nodiscard]] Status send(const WheelCommand& cmd) override;
  void stopNow() override;
  [[nodiscard]] Result<MotorState> poll() override;
  void close() override;

  void advance(std::int64_t dt_ns) noexcept;  // without a Clock
  // A lost link ends the session as the real links do: the setpoint is zero and the motors are
  // disabled, so nothing moves again until the caller enables and sends.
  void setLinkDown(bool down) noexcept {
    link_down_ = down;
    if (down) {
      set_ = {};
      enabled_ = false;
    }
  }
  void failNext(Fault f) noexcept { fail_next_ = f; }
  void setBumpers(std::uint16_t b) noexcept { bumpers_ = b; }
  void setEStop(bool on) noexcept { estop_ = on; }
  void setStall(bool on) noexcept { stall_ = on; }

  // Ground truth and what the platform sent.
  [[nodiscard]] WheelCommand setpoint() const noexcept { return set_; }
  [[nodiscard]] double trueV() const noexcept { return v_; }
  [[nodiscard]] double trueW() const noexcept { return w_; }
  [[nodiscard]] double trueX() const noexcept { return x_; }
  [[nodiscard]] double trueTheta() const noexcept { return th_; }
  [[nodiscard]] bool motorsEnabled() const noexcept { return enabled_; }
  [[nodiscard]] std::uint32_t sends() const noexcept { return sends_; }
  [[nodiscard]] std::uint32_t stops() const noexcept { return stops_; }
  [[nodiscard]] std::int64_t nowNs() const noexcept { return t_ns_; }

 private:
  void advanceTo(std::int64_t t_ns) noexcept;
  [[nodiscard]] Status check() noexcept;

  FakeMotorLinkConfig cfg_;
  const Clock* clock_;
  bool open_ = false, link_down_ = false, enabled_ = false, estop_ = false, stall_ = false;
  Fault fail_next_ = Fault::kNone;
  std::uint16_t bumpers_ = 0;
  WheelCommand set_{};
  double v_ = 0, w_ = 0, x_ = 0, y_ = 0, th_ = 0;
  std::int64_t t_ns_ = 0, next_status_ns_ = 0;
  std::uint32_t sends_ = 0, stops_ = 0;
  MotorState state_{};
};

}  // namespace ff::hal::sim
