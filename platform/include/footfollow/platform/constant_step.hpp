#pragma once
// Bring-up step (sim.step = "constant"): FOLLOW at a constant forward speed, so the wheels, the
// link and every supervisor check can be exercised without the vision pipeline.
// Thread: the vision thread. No allocation.
#include "footfollow/platform/vision_step.hpp"

namespace ff::platform {

class ConstantStep final : public VisionStep {
 public:
  explicit ConstantStep(float v_mps) noexcept : v_mps_(v_mps) {}
  FirmwareOutput step(const StepInputs& in) noexcept override {
    FirmwareOutput o;
    o.mode = FollowMode::kFollow;
    o.cmd = hal::WheelCommand{v_mps_, 0.0f};
    o.illuminance_lx = in.illuminance_lx;
    o.light_ok = in.light_ok;
    return o;
  }

 private:
  float v_mps_;
};

}  // namespace ff::platform
