#pragma once
// Supervisor: the pure decision "may the wheels move this tick?". It sees one TickInputs per
// control tick and latches the first stop condition it finds; a latched stop holds until an
// explicit rearm() that is accepted only while the commanded speed is zero and no condition
// holds any more. It never clears on its own (a link that comes back does not restart the robot).
// Stop conditions (checked in this order, first one wins, Fault in brackets):
//   SIGINT/SIGTERM [kShutdown]; tick early, late (> tolerance) or missing [kTickJitter];
//   motor link error [kLinkLost]; no status packet for > status_timeout [kLinkLost];
//   e-stop [kEStop]; bumper or stall [kBumperOrStall]; no firmware output for > frame_timeout
//   [kFrameTimeout]; firmware step longer than its budget [kOverrun]; light sensor failed or
//   silent for > light_timeout, if required [kLightSensor]; an internal-error bit in the firmware
//   output [kInternal] (sticky, so it also blocks re-arming); target lost [kTrackLost]; the
//   firmware's own latched stop [its fault].
// Pure: no clock, no I/O, no allocation; deterministic. Thread: the control loop only.
#include <cstdint>

#include "footfollow/core/result.hpp"
#include "footfollow/platform/firmware_output.hpp"

namespace ff::platform {

struct SupervisorConfig {
  std::int64_t tick_period_ns = 20'000'000;     // 50 Hz
  std::int64_t tick_tolerance_ns = 5'000'000;   // allowed wake-up lateness
  std::int64_t frame_timeout_ns = 200'000'000;  // T_frame
  std::int64_t status_timeout_ns = 300'000'000;
  std::int64_t step_budget_ns = 40'000'000;
  bool light_required = true;
  std::int64_t light_timeout_ns = 1'000'000'000;
  bool stop_on_target_lost = true;
};

struct TickInputs {
  std::int64_t t_scheduled_ns = 0;   // the tick's absolute deadline
  std::int64_t t_wake_ns = 0;        // when the loop actually woke
  bool shutdown = false;
  bool link_error = false;           // last send()/poll() failed
  std::int64_t t_last_status_ns = 0; // loop-clock time a new status packet was last seen
  bool estop = false, bumper_or_stall = false;
  std::int64_t t_last_output_ns = 0; // FirmwareOutput::t_done_ns (or the loop start)
  std::int64_t last_step_ns = 0;
  FollowMode mode = FollowMode::kIdle;
  Fault firmware_fault = Fault::kNone;
  std::uint32_t internal_errors = 0;  // ff::InternalError bits of the latest firmware output
  bool light_failed = false;
  std::int64_t t_last_light_ns = 0;  // last good light reading
};

class Supervisor {
 public:
  explicit Supervisor(const SupervisorConfig& c) noexcept : cfg_(c) {}

  // The condition that holds in this tick, ignoring the latch (kNone = all clear). Updates the
  // tick-period history, so call it exactly once per tick (evaluate() does).
  [[nodiscard]] Fault check(const TickInputs& in) noexcept;
  // check() + latch. Returns the latched reason (kNone = wheels may move).
  Fault evaluate(const TickInputs& in) noexcept;
  // Explicit re-arm: accepted (latch cleared) only if commanded_zero and the last evaluated tick
  // was all clear; otherwise the error says what still holds (kBadArgument if the command is not zero).
  [[nodiscard]] Status rearm(bool commanded_zero) noexcept;

  [[nodiscard]] bool stopped() const noexcept { return latched_ != Fault::kNone; }
  [[nodiscard]] Fault reason() const noexcept { return latched_; }
  [[nodiscard]] Fault lastCondition() const noexcept { return last_condition_; }
  [[nodiscard]] const SupervisorConfig& config() const noexcept { return cfg_; }

 private:
  SupervisorConfig cfg_;
  Fault latched_ = Fault::kNone;
  Fault last_condition_ = Fault::kNone;
  std::int64_t prev_scheduled_ns_ = INT64_MIN;
};

}  // namespace ff::platform
