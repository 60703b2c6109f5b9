#include "footfollow/control/ibvs.hpp"

#include "footfollow/core/detmath.hpp"

namespace ff::control {
namespace dm = ff::detmath;

Result<IbvsController> IbvsController::create(const camera::CameraModel& model, const IbvsConfig& cfg) noexcept {
  if (!dm::isFinite(cfg.lambda_v) || !(cfg.lambda_v > 0.0)) return fail(Fault::kBadArgument);
  if (!dm::isFinite(cfg.lambda_w) || !(cfg.lambda_w > 0.0)) return fail(Fault::kBadArgument);
  if (!dm::isFinite(cfg.min_virtual_y_px) || !(cfg.min_virtual_y_px > 0.0)) return fail(Fault::kBadArgument);
  auto t = model.virtualFromCentred(cfg.target_px);
  if (!t || t->y < cfg.min_virtual_y_px) return fail(Fault::kBadArgument);  // goal beyond the guard
  return IbvsController(model, cfg, *t);
}

Result<VelocityCommand> IbvsController::law(Vec2 s_v, Vec2 target_v) const noexcept {
  if (!dm::isFinite(s_v.x) || !dm::isFinite(s_v.y) || !dm::isFinite(target_v.x) || !dm::isFinite(target_v.y))
    return fail(Fault::kBadArgument);
  // Horizon guard: y' >= min (this also rejects y' <= 0, at or above the horizon).
  if (!(s_v.y >= cfg_.min_virtual_y_px)) return fail(Fault::kNearHorizon);
  // Eq. 7: u = -Lambda J^-1 e'.
  const Eigen::Matrix2d ji = imageJacobianInverseMatrix(s_v, model_.f_px(), model_.H_m());
  const Eigen::Vector2d e = toEigen(s_v) - toEigen(target_v);
  const Eigen::Vector2d lambda(cfg_.lambda_v, cfg_.lambda_w);
  const Eigen::Vector2d q = -(lambda.asDiagonal() * (ji * e));
  VelocityCommand u{q.x(), q.y()};
  if (!u.isFinite()) return fail(Fault::kBadArgument);
  return u;
}

Result<IbvsOutput> IbvsController::step(Vec2 s_px) const noexcept {
  auto g = model_.groundFromCentred(s_px);
  if (!g) return fail(g.error());
  auto sv = model_.virtualFromGround(*g);
  if (!sv) return fail(sv.error());
  const Vec2 t = target_v_;
  auto u = law(*sv, t);
  if (!u) return fail(u.error());
  IbvsOutput out;
  out.u = *u;
  out.s_v = *sv;
  out.e_v = Vec2{sv->x - t.x, sv->y - t.y};
  out.ground = *g;
  return out;
}

}  // namespace ff::control
