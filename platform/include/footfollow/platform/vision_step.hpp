#pragma once
// The firmware step as the platform sees it: one call per camera frame, on the vision thread.
// Implementations wrap the pure firmware (firmware/follow); tests use scripted ones. The step must
// not allocate, block or read clocks: time and sensor values arrive in StepInputs.
#include <cstdint>

#include "footfollow/hal/camera.hpp"
#include "footfollow/hal/motor_link.hpp"
#include "footfollow/platform/firmware_output.hpp"

namespace ff::platform {

struct StepInputs {
  const hal::Frame* frame = nullptr;
  std::int64_t t_ns = 0;            // the frame's capture time (driver timestamp, loop clock): the
                                    // firmware's only time input, so dt is capture-to-capture
  float illuminance_lx = 0.0f;
  bool light_ok = true;
  hal::MotorState motor{};          // latest status from the base
};

class VisionStep {
 public:
  virtual ~VisionStep() = default;
  // Fills cmd, mode, fault (the worker fills the timing fields).
  virtual FirmwareOutput step(const StepInputs& in) noexcept = 0;
  // Operator re-arm forwarded to the firmware's own STOPPED latch (if it has one).
  virtual void rearm() noexcept {}
};

}  // namespace ff::platform
