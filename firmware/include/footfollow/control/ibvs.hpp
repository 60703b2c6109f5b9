#pragma once
// Image-based visual servoing, paper eq. 7: u = -Lambda J^-1 e', e' = s' - s*'.
// The feature s is the mean of the feet's lowest points in the tilted image (O_i-xy, px); the
// camera model converts it and the target s* (the tilted image centre) to the virtual camera.
// Horizon guard: J is singular at y' = 0. A feature whose virtual y' < min_virtual_y_px (or
// above the horizon) gives Fault::kNearHorizon and no command; the caller commands zero.
// Output is unlimited: pass it through control::Limiter.
// Thread: any (immutable after create(); the program calls it on the vision thread). Deterministic: yes. No allocation.
#include "footfollow/camera/camera_model.hpp"
#include "footfollow/control/image_jacobian.hpp"
#include "footfollow/control/velocity_command.hpp"
#include "footfollow/core/result.hpp"

namespace ff::control {

struct IbvsConfig {
  double lambda_v = 0.6;             // 1/s, paper §3.2.6
  double lambda_w = 1.8;             // 1/s, paper §3.2.6
  // 25 px with f = 500 px, H = 0.35 m is Z' = f H / y' = 7 m: farther feet are not followed.
  // The unlimited law grows like v = lambda_v (rho^2/Z* - Z') (docs/control.md), so the guard
  // also bounds the raw command (15 m/s at 7 m, before the limiter).
  double min_virtual_y_px = 25.0;
  // s* in O_i-xy (px). The paper's target is the tilted image centre (0, 0). Any other pixel
  // (e.g. one taught by recording where the feet appear at the wanted distance) works the same.
  Vec2 target_px{0.0, 0.0};
};

struct IbvsOutput {
  VelocityCommand u;   // unlimited
  Vec2 s_v;            // s'  (px)
  Vec2 e_v;            // e' = s' - s*'  (px)
  camera::GroundPoint ground;  // the feet on the ground, axle frame (for the protective stop)
};

class IbvsController {
 public:
  // Fault::kBadArgument unless gains are finite and > 0 and min_virtual_y_px is finite and > 0.
  [[nodiscard]] static Result<IbvsController> create(const camera::CameraModel& model, const IbvsConfig& cfg) noexcept;

  // s_px: the feature in O_i-xy (centred). kBadArgument if non-finite, kNearHorizon as above.
  [[nodiscard]] Result<IbvsOutput> step(Vec2 s_px) const noexcept;
  // The law alone, in virtual coordinates (used by tests and simulations).
  [[nodiscard]] Result<VelocityCommand> law(Vec2 s_v, Vec2 target_v) const noexcept;

  [[nodiscard]] const camera::CameraModel& model() const noexcept { return model_; }
  [[nodiscard]] const IbvsConfig& config() const noexcept { return cfg_; }
  // s*' : the target converted to the virtual camera.
  [[nodiscard]] Vec2 virtualTarget() const noexcept { return target_v_; }

 private:
  IbvsController(const camera::CameraModel& m, const IbvsConfig& c, Vec2 t) noexcept : model_(m), cfg_(c), target_v_(t) {}
  camera::CameraModel model_;
  IbvsConfig cfg_;
  Vec2 target_v_;
};

}  // namespace ff::control
