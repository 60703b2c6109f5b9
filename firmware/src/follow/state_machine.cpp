#include "footfollow/follow/state_machine.hpp"

#include "footfollow/core/detmath.hpp"

namespace ff::follow {
namespace dm = ff::detmath;

namespace {

// STOPPED, on an arm edge: why it may not arm (kNone: it may). A fault condition refuses even
// before its debounce has run out; so does a base that moves or a command that is not zero.
[[nodiscard]] Event armRefusal(const Inputs& in, Reason fault, bool time_ok, const StateMachineConfig& c) noexcept {
  const BaseInputs& b = in.base;
  const bool fault_active = fault != Reason::kNone || b.estop || !b.link_ok || b.bumper || b.stall ||
                            !(b.battery_V >= c.low_battery_V) || in.op.stop || !time_ok;
  const bool at_rest = in.command_zero && dm::isFinite(b.v_mps) && dm::isFinite(b.w_radps) &&
                       dm::absd(b.v_mps) <= c.rest_v_mps && dm::absd(b.w_radps) <= c.rest_w_radps;
  if (fault_active) return Event::kArmRefusedFault;
  if (!at_rest) return Event::kArmRefusedMoving;
  return Event::kNone;
}

// What the wheels may do in state s after the step.
[[nodiscard]] Motion motionFor(State s, bool good, bool just_acquired, bool searching) noexcept {
  switch (s) {
    case State::kFollow:
      // Within T of a low-confidence stretch the robot already slows: in doubt, zero.
      return good && !just_acquired ? Motion::kServo : Motion::kRampDown;
    case State::kLost:
      return searching ? Motion::kSearch : Motion::kRampDown;
    default:
      return Motion::kHold;
  }
}

// What the vision pipeline runs on the next frame, from the state after the step.
void setPipeline(State s, const VisionInputs& v, StepResult& out) noexcept {
  out.learn_background = s == State::kStandby && !v.background_ready;
  out.run_acquisition = s == State::kStandby || s == State::kAcquire;
  out.run_tracker = s == State::kFollow || s == State::kLost;
}

}  // namespace

const char* motionName(Motion m) noexcept {
  switch (m) {
    case Motion::kHold: return "hold";
    case Motion::kServo: return "servo";
    case Motion::kRampDown: return "ramp_down";
    case Motion::kSearch: return "search";
  }
  return "unknown";
}

Result<StateMachine> StateMachine::create(const StateMachineConfig& c) noexcept {
  if (c.acquire_frames < 1 || c.acquire_miss_frames < 0 || c.reacquire_frames < 1) return fail(Fault::kBadArgument);
  if (!dm::isFinite(c.confidence_threshold) || c.confidence_threshold < 0.0f || c.confidence_threshold > 1.0f)
    return fail(Fault::kBadArgument);
  if (c.lost_after_ns <= 0 || c.search_timeout_ns <= 0 || c.low_battery_hold_ns < 0) return fail(Fault::kBadArgument);
  if (!dm::isFinite(c.low_battery_V) || !dm::isFinite(c.rest_v_mps) || !dm::isFinite(c.rest_w_radps) ||
      c.rest_v_mps < 0.0f || c.rest_w_radps < 0.0f)
    return fail(Fault::kBadArgument);
  StateMachine m(c);
  m.last_ = Transition{State::kStopped, State::kStopped, Reason::kPowerOn, 0};
  return m;
}

bool StateMachine::good_(const VisionInputs& v) const noexcept {
  return v.feature_valid && dm::isFinite(v.confidence) && v.confidence >= cfg_.confidence_threshold;
}

void StateMachine::enter_(State s, Reason r, std::int64_t t_ns, StepResult& out) noexcept {
  last_ = Transition{state_, s, r, t_ns};
  state_ = s;
  out.transitioned = true;
  stop_reason_ = s == State::kStopped ? r : Reason::kNone;
  acquire_count_ = 0;
  acquire_misses_ = 0;
  low_ = false;
  confirmations_ = 0;
  searching_ = false;
  if (s == State::kLost) lost_since_ns_ = t_ns;
}

Reason StateMachine::activeFault_(const Inputs& in, std::int64_t t_ns) noexcept {
  const BaseInputs& b = in.base;
  // Battery: debounced; a non-finite reading counts as low. Only meaningful with a live link.
  const bool low_now = b.link_ok && !(b.battery_V >= cfg_.low_battery_V);
  if (low_now && !battery_low_) battery_low_since_ns_ = t_ns;
  battery_low_ = low_now;
  if (b.estop) return Reason::kEStop;
  if (!b.link_ok) return Reason::kLinkLost;
  if (b.bumper) return Reason::kBumper;
  if (b.stall) return Reason::kStall;
  if (battery_low_ && t_ns - battery_low_since_ns_ >= cfg_.low_battery_hold_ns) return Reason::kLowBattery;
  if (in.op.stop) return Reason::kOperatorStop;
  return Reason::kNone;
}

StepResult StateMachine::step(const Inputs& in, std::int64_t t_ns) noexcept {
  StepResult out;
  const bool arm_edge = in.op.arm && !arm_prev_;
  arm_prev_ = in.op.arm;
  const bool time_ok = !have_time_ || t_ns >= last_t_ns_;
  if (time_ok) {
    last_t_ns_ = t_ns;
    have_time_ = true;
  }
  const Reason fault = activeFault_(in, t_ns);
  const VisionInputs& v = in.vision;

  if (state_ != State::kStopped) {
    if (!time_ok) {
      enter_(State::kStopped, Reason::kBadInput, t_ns, out);
    } else if (fault != Reason::kNone) {
      enter_(State::kStopped, fault, t_ns, out);
    }
  }
  if (arm_edge && state_ != State::kStopped) out.event = Event::kArmIgnored;

  if (!out.transitioned) {
    switch (state_) {
      case State::kStopped:
        if (!arm_edge) break;
        out.event = armRefusal(in, fault, time_ok, cfg_);
        if (out.event == Event::kNone) enter_(State::kStandby, Reason::kArmed, t_ns, out);
        break;
      case State::kStandby:
        if (v.background_ready && v.person_found) {
          enter_(State::kAcquire, Reason::kPersonDetected, t_ns, out);
          acquire_count_ = 1;
          if (acquire_count_ >= cfg_.acquire_frames) enter_(State::kFollow, Reason::kAcquired, t_ns, out);
        }
        break;
      case State::kAcquire:
        if (v.person_found) {
          acquire_misses_ = 0;
          acquire_count_ = v.person_consistent ? acquire_count_ + 1 : 1;
          if (acquire_count_ >= cfg_.acquire_frames) enter_(State::kFollow, Reason::kAcquired, t_ns, out);
        } else if (++acquire_misses_ > cfg_.acquire_miss_frames) {
          enter_(State::kStandby, Reason::kAcquireAborted, t_ns, out);
        }
        break;
      case State::kFollow:
        if (good_(v)) {
          low_ = false;
        } else {
          if (!low_) {
            low_ = true;
            low_since_ns_ = t_ns;
          }
          if (t_ns - low_since_ns_ > cfg_.lost_after_ns) enter_(State::kLost, Reason::kConfidenceLow, t_ns, out);
        }
        break;
      case State::kLost:
        if (t_ns - lost_since_ns_ > cfg_.search_timeout_ns) {
          enter_(State::kStopped, Reason::kSearchTimeout, t_ns, out);
          break;
        }
        confirmations_ = (good_(v) && v.near_prediction) ? confirmations_ + 1 : 0;
        if (confirmations_ >= cfg_.reacquire_frames) enter_(State::kFollow, Reason::kReacquired, t_ns, out);
        break;
    }
  }

  // Search only once the ramp has reached zero in LOST; then keep turning (the command is not zero).
  if (state_ == State::kLost && cfg_.search_rotation && in.command_zero) searching_ = true;
  out.state = state_;
  out.last = last_;
  out.stop_reason = state_ == State::kStopped ? stop_reason_ : Reason::kNone;
  out.motion = motionFor(state_, good_(v), out.transitioned && last_.reason == Reason::kAcquired, searching_);
  setPipeline(state_, v, out);
  return out;
}

}  // namespace ff::follow
