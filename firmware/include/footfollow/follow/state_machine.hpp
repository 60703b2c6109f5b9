#pragma once
// The follow state machine (issue 3, item 5). Pure: step(inputs, t_ns) depends only on the inputs,
// the time given and the machine's own state; no clock, no I/O, no allocation. It decides what
// the wheels may do (Motion) and what the vision pipeline should run; it never computes a speed.
//
//            arm (at rest, no fault)        person found           K consistent frames
//   STOPPED ------------------------> STANDBY ----------> ACQUIRE --------------------> FOLLOW
//     ^  ^                               ^   candidate gone   |                         |   ^
//     |  |                               +--------------------+    conf < thr for > T   |   | M confirmations
//     |  +-- fault / operator stop from any state -------------------------------------+   | near prediction
//     +----- search timeout -------------------------------------------------------- LOST <-+--+
// STOPPED is latched: a fault clearing never restarts anything; arm is edge-triggered.
// Thread: one caller (the vision thread, inside FirmwareStep). Deterministic: yes.
#include <cstdint>

#include "footfollow/core/result.hpp"
#include "footfollow/follow/follow_state.hpp"

namespace ff::follow {

struct StateMachineConfig {
  int acquire_frames = 5;                        // K: consistent detections before FOLLOW
  int acquire_miss_frames = 3;                   // ACQUIRE -> STANDBY after more misses in a row
  float confidence_threshold = 0.3f;             // tracker confidence, 0..1
  std::int64_t lost_after_ns = 500'000'000;      // T
  int reacquire_frames = 5;                      // M
  std::int64_t search_timeout_ns = 10'000'000'000;
  bool search_rotation = false;                  // LOST: turn in place once stopped (optional)
  float low_battery_V = 11.0f;                   // Pioneer 3-DX: 12 V lead-acid
  std::int64_t low_battery_hold_ns = 2'000'000'000;  // debounce (battery sags under load)
  float rest_v_mps = 0.02f;                      // "at rest" for re-arm: measured |v| and |w|
  float rest_w_radps = 0.05f;
};

struct VisionInputs {
  bool background_ready = false;   // STANDBY: the background model is complete
  bool person_found = false;       // background difference found a person region this frame
  bool person_consistent = false;  // ... and it agrees with the previous frame's region
  bool feature_valid = false;      // tracking: s is valid this frame
  float confidence = 0.0f;         // tracking confidence 0..1 (non-finite counts as 0)
  bool near_prediction = false;    // tracking: s is near the prediction (LOST re-acquisition)
};

struct BaseInputs {
  bool link_ok = false;     // motor link alive (its own timeout already applied)
  bool bumper = false;
  bool stall = false;
  bool estop = false;
  float battery_V = 0.0f;
  float v_mps = 0.0f;       // measured
  float w_radps = 0.0f;
};

struct OperatorInputs {
  bool arm = false;   // level; the machine acts on its rising edge
  bool stop = false;  // level; while true nothing can be armed
};

struct Inputs {
  VisionInputs vision;
  BaseInputs base;
  OperatorInputs op;
  bool command_zero = true;  // the last wheel command sent was exactly zero
};

enum class Motion : std::uint8_t {
  kHold = 0,      // zero at once
  kServo = 1,     // IBVS through the limits
  kRampDown = 2,  // ramp v and w to zero at the acceleration limits
  kSearch = 3,    // turn in place (LOST with search_rotation, once stopped)
};
[[nodiscard]] const char* motionName(Motion m) noexcept;

struct Transition {
  State from = State::kStopped;
  State to = State::kStopped;
  Reason reason = Reason::kPowerOn;
  std::int64_t t_ns = 0;
};

struct StepResult {
  State state = State::kStopped;
  Motion motion = Motion::kHold;
  bool transitioned = false;
  Transition last;             // this step's transition if transitioned, else the previous one
  Reason stop_reason = Reason::kPowerOn;  // why STOPPED (latched); kNone when not STOPPED
  Event event = Event::kNone;
  // What the vision pipeline should run on the NEXT frame (from the state after this step).
  bool learn_background = false;
  bool run_acquisition = false;
  bool run_tracker = false;
};

class StateMachine {
 public:
  // kBadArgument unless counts >= 1, times > 0, threshold in [0, 1], all finite.
  [[nodiscard]] static Result<StateMachine> create(const StateMachineConfig& cfg) noexcept;

  StepResult step(const Inputs& in, std::int64_t t_ns) noexcept;

  [[nodiscard]] State state() const noexcept { return state_; }
  [[nodiscard]] Reason stopReason() const noexcept { return stop_reason_; }
  [[nodiscard]] const StateMachineConfig& config() const noexcept { return cfg_; }

 private:
  explicit StateMachine(const StateMachineConfig& c) noexcept : cfg_(c) {}
  void enter_(State s, Reason r, std::int64_t t_ns, StepResult& out) noexcept;
  [[nodiscard]] Reason activeFault_(const Inputs& in, std::int64_t t_ns) noexcept;
  [[nodiscard]] bool good_(const VisionInputs& v) const noexcept;

  StateMachineConfig cfg_;
  State state_ = State::kStopped;
  Reason stop_reason_ = Reason::kPowerOn;
  Transition last_{};
  bool have_time_ = false;
  std::int64_t last_t_ns_ = 0;
  bool arm_prev_ = false;
  bool battery_low_ = false;
  std::int64_t battery_low_since_ns_ = 0;
  int acquire_count_ = 0;
  int acquire_misses_ = 0;
  bool low_ = false;
  std::int64_t low_since_ns_ = 0;
  std::int64_t lost_since_ns_ = 0;
  int confirmations_ = 0;
  bool searching_ = false;
};

}  // namespace ff::follow
