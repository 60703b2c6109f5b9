#pragma once
// Position-based baseline after Nakano et al.: reconstruct the feet's ground point from s with the
// camera model, then control distance rho and bearing beta (positive to the right):
//   v = lambda_d (rho - rho*),  w = -lambda_b beta.
// With lambda_d = lambda_v and lambda_b = lambda_w this has the same linearisation at the goal as
// IBVS (docs/control.md), so the two differ only in where their goal lies under model error.
// Output is unlimited: pass it through control::Limiter.
// Thread: any (immutable after create(); the program calls it on the vision thread). Deterministic: yes. No allocation.
#include "footfollow/camera/camera_model.hpp"
#include "footfollow/control/velocity_command.hpp"
#include "footfollow/core/result.hpp"

namespace ff::control {

struct PbvsConfig {
  double lambda_d = 0.6;      // 1/s, on distance
  double lambda_b = 1.8;      // 1/s, on bearing
  double distance_m = 0.0;    // rho*; <= 0 means "where the model's optical axis meets the ground"
};

struct PbvsOutput {
  VelocityCommand u;            // unlimited
  camera::GroundPoint ground;   // reconstructed feet, axle frame
  double distance_m = 0.0;      // rho (reconstructed)
  double bearing_rad = 0.0;     // beta (reconstructed, right positive)
};

class PbvsController {
 public:
  [[nodiscard]] static Result<PbvsController> create(const camera::CameraModel& model, const PbvsConfig& cfg) noexcept;
  [[nodiscard]] Result<PbvsOutput> step(camera::Vec2 s_px) const noexcept;
  [[nodiscard]] double goalDistance_m() const noexcept { return goal_m_; }

 private:
  PbvsController(const camera::CameraModel& m, const PbvsConfig& c, double goal) noexcept : model_(m), cfg_(c), goal_m_(goal) {}
  camera::CameraModel model_;
  PbvsConfig cfg_;
  double goal_m_;
};

}  // namespace ff::control
