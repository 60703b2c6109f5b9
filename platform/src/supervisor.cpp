#include "footfollow/platform/supervisor.hpp"

namespace ff::platform {

Fault Supervisor::check(const TickInputs& in) noexcept {
  const std::int64_t now = in.t_wake_ns;
  Fault f = Fault::kNone;
  const std::int64_t late = in.t_wake_ns - in.t_scheduled_ns;
  const bool missing = prev_scheduled_ns_ != INT64_MIN && in.t_scheduled_ns - prev_scheduled_ns_ != cfg_.tick_period_ns;
  prev_scheduled_ns_ = in.t_scheduled_ns;

  if (in.shutdown) {
    f = Fault::kShutdown;
  } else if (late < 0 || late > cfg_.tick_tolerance_ns || missing) {
    f = Fault::kTickJitter;
  } else if (in.link_error || now - in.t_last_status_ns > cfg_.status_timeout_ns) {
    f = Fault::kLinkLost;
  } else if (in.estop) {
    f = Fault::kEStop;
  } else if (in.bumper_or_stall) {
    f = Fault::kBumperOrStall;
  } else if (now - in.t_last_output_ns > cfg_.frame_timeout_ns) {
    f = Fault::kFrameTimeout;
  } else if (in.last_step_ns > cfg_.step_budget_ns) {
    f = Fault::kOverrun;
  } else if (cfg_.light_required && (in.light_failed || now - in.t_last_light_ns > cfg_.light_timeout_ns)) {
    f = Fault::kLightSensor;
  } else if (in.internal_errors != 0) {
    f = Fault::kInternal;
  } else if (cfg_.stop_on_target_lost && in.mode == FollowMode::kLost) {
    f = Fault::kTrackLost;
  } else if (in.mode == FollowMode::kStopped) {
    f = in.firmware_fault != Fault::kNone ? in.firmware_fault : Fault::kBadArgument;
  }
  last_condition_ = f;
  return f;
}

Fault Supervisor::evaluate(const TickInputs& in) noexcept {
  const Fault f = check(in);
  if (latched_ == Fault::kNone && f != Fault::kNone) latched_ = f;
  return latched_;
}

Status Supervisor::rearm(bool commanded_zero) noexcept {
  if (!commanded_zero) return fail(Fault::kBadArgument);
  if (last_condition_ != Fault::kNone) return fail(last_condition_);
  // A shutdown is final.
  if (latched_ == Fault::kShutdown) return fail(Fault::kShutdown);
  latched_ = Fault::kNone;
  return {};
}

}  // namespace ff::platform
