#pragma once
// The one firmware output: what the frame thread publishes after each firmware step, for the
// control loop to act on and to log. It carries the follow state, the stop reason and fault, the
// command, the firmware's step record (s, s', e', raw and limited command, limit flags, feet
// distance, confidence), the light the step saw and the internal-error bits.
// Trivially copyable (it travels through a TripleBuffer). Times in ns of the loop's clock.
#include <cstdint>
#include <type_traits>

#include "footfollow/core/result.hpp"
#include "footfollow/follow/follow_loop.hpp"
#include "footfollow/hal/motor_link.hpp"

namespace ff::platform {

// The follow state machine's situation, as far as the supervisor needs it.
enum class FollowMode : std::uint8_t {
  kIdle = 0,     // standby/acquire: wheels held at zero, not a fault
  kFollow = 1,   // target tracked: cmd is valid
  kLost = 2,     // target lost: the supervisor stops
  kStopped = 3,  // the firmware latched its own stop (fault says why)
};

struct FirmwareOutput {
  hal::WheelCommand cmd{};         // wheel command from the firmware (already limited)
  FollowMode mode = FollowMode::kIdle;
  Fault fault = Fault::kNone;      // firmware stop reason (mode == kStopped)
  Fault vision_fault = Fault::kNone;  // error of this frame's tracker call, if any
  std::uint32_t internal_errors = 0;  // ff::InternalError bits (sticky); non-zero stops and blocks arming
  follow::StepRecord record{};     // the firmware's own record of this step
  float illuminance_lx = 0.0f;     // light sensor reading the step saw
  bool light_ok = false;           // ... and whether the sensor was healthy
  std::uint32_t frame_seq = 0;     // camera sequence of the frame it came from
  std::int64_t t_capture_ns = 0;   // frame capture time (the firmware's time input)
  std::int64_t t_done_ns = 0;      // when the step finished (loop clock); 0 = never published
  std::int64_t step_ns = 0;        // how long the firmware step took
};
static_assert(std::is_trivially_copyable_v<FirmwareOutput>);

}  // namespace ff::platform
