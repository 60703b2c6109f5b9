#include "footfollow/control/pbvs.hpp"

#include <Eigen/Core>

#include "footfollow/core/detmath.hpp"

namespace ff::control {
namespace dm = ff::detmath;

Result<PbvsController> PbvsController::create(const camera::CameraModel& model, const PbvsConfig& cfg) noexcept {
  if (!dm::isFinite(cfg.lambda_d) || !(cfg.lambda_d > 0.0)) return fail(Fault::kBadArgument);
  if (!dm::isFinite(cfg.lambda_b) || !(cfg.lambda_b > 0.0)) return fail(Fault::kBadArgument);
  if (!dm::isFinite(cfg.distance_m)) return fail(Fault::kBadArgument);
  const double goal = cfg.distance_m > 0.0 ? cfg.distance_m : camera::CameraModel::distance_m(model.targetGround());
  return PbvsController(model, cfg, goal);
}

Result<PbvsOutput> PbvsController::step(camera::Vec2 s_px) const noexcept {
  auto g = model_.groundFromCentred(s_px);
  if (!g) return fail(g.error());
  PbvsOutput out;
  out.ground = *g;
  out.distance_m = camera::CameraModel::distance_m(*g);
  out.bearing_rad = camera::CameraModel::bearingRight_rad(*g);
  // [v, w] = diag(lambda_d, -lambda_b) [rho - rho*, beta].
  const Eigen::Vector2d gain(cfg_.lambda_d, -cfg_.lambda_b);
  const Eigen::Vector2d err(out.distance_m - goal_m_, out.bearing_rad);
  const Eigen::Vector2d u = gain.asDiagonal() * err;
  out.u = VelocityCommand{u.x(), u.y()};
  if (!out.u.isFinite()) return fail(Fault::kBadArgument);
  return out;
}

}  // namespace ff::control
