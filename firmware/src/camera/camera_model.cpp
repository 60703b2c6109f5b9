#include "footfollow/camera/camera_model.hpp"

#include "footfollow/core/detmath.hpp"

namespace ff::camera {
namespace dm = ff::detmath;

Result<CameraModel> CameraModel::create(const CameraParams& p) noexcept {
  const Intrinsics& in = p.intrinsics;
  const Mount& m = p.mount;
  const double vals[] = {in.f_px, in.cx_px, in.cy_px, m.height_m, m.tilt_rad, m.forward_m, m.lateral_m};
  for (double v : vals) {
    if (!dm::isFinite(v)) return fail(Fault::kBadArgument);
  }
  if (in.f_px < 50.0 || in.f_px > 5000.0) return fail(Fault::kBadArgument);
  if (m.height_m <= 0.05 || m.height_m > 3.0) return fail(Fault::kBadArgument);
  if (m.tilt_rad < 0.0 || m.tilt_rad > degToRad(80.0)) return fail(Fault::kBadArgument);
  if (dm::absd(m.forward_m) > 2.0 || dm::absd(m.lateral_m) > 2.0) return fail(Fault::kBadArgument);

  CameraModel c;
  c.p_ = p;
  const double sin_t = dm::sin(m.tilt_rad), cos_t = dm::cos(m.tilt_rad);
  // X_cam = [1, 0, 0], Y_cam = [0, cos t, -sin t], Z_cam = [0, sin t, cos t] (columns).
  c.camera_to_axle_ << 1.0, 0.0, 0.0,
                       0.0, cos_t, sin_t,
                       0.0, -sin_t, cos_t;
  c.origin_m_ = Eigen::Vector3d(m.lateral_m, 0.0, m.forward_m);
  auto g = c.groundFromCentred(Vec2{0.0, 0.0});
  if (!g) return fail(Fault::kBadArgument);  // optical axis does not meet the ground (tilt ~ 0)
  auto v = c.virtualFromGround(*g);
  if (!v) return fail(Fault::kBadArgument);
  c.target_g_ = *g;
  c.target_v_ = *v;
  return c;
}

Vec2 CameraModel::centred(double u_px, double v_px) const noexcept {
  return Vec2{u_px - p_.intrinsics.cx_px, v_px - p_.intrinsics.cy_px};
}

Result<GroundPoint> CameraModel::groundFromCentred(Vec2 xy) const noexcept {
  if (!dm::isFinite(xy.x) || !dm::isFinite(xy.y)) return fail(Fault::kBadArgument);
  const double f = p_.intrinsics.f_px;
  // Ray direction in the axle frame: x * X_cam + y * Y_cam + f * Z_cam.
  const Eigen::Vector3d d = camera_to_axle_ * Eigen::Vector3d(xy.x, xy.y, f);
  if (d.y() <= kMinRayDown * f) return fail(Fault::kNearHorizon);
  const double t = p_.mount.height_m / d.y();
  const Eigen::Vector3d hit = origin_m_ + t * d;
  GroundPoint g{hit.x(), hit.z()};
  if (!(g.z_m >= kMinGroundZ_m)) return fail(Fault::kNearHorizon);
  return g;
}

Result<Vec2> CameraModel::virtualFromGround(GroundPoint g) const noexcept {
  if (!dm::isFinite(g.x_m) || !dm::isFinite(g.z_m)) return fail(Fault::kBadArgument);
  if (!(g.z_m >= kMinGroundZ_m)) return fail(Fault::kNearHorizon);
  // Eq. 3: [x', y'] = f [X', H] / Z'.
  const Eigen::Vector2d s = p_.intrinsics.f_px * Eigen::Vector2d(g.x_m, p_.mount.height_m) / g.z_m;
  return Vec2{s.x(), s.y()};
}

Result<Vec2> CameraModel::virtualFromCentred(Vec2 xy) const noexcept {
  auto g = groundFromCentred(xy);
  if (!g) return fail(g.error());
  return virtualFromGround(*g);
}

Result<Vec2> CameraModel::centredFromGround(GroundPoint g) const noexcept {
  if (!dm::isFinite(g.x_m) || !dm::isFinite(g.z_m)) return fail(Fault::kBadArgument);
  // The ground point seen from the optical centre, in the camera's axes.
  const Eigen::Vector3d r = Eigen::Vector3d(g.x_m, p_.mount.height_m, g.z_m) - origin_m_;
  const Eigen::Vector3d c = camera_to_axle_.transpose() * r;
  if (!(c.z() > 1e-6)) return fail(Fault::kNearHorizon);
  const double f = p_.intrinsics.f_px;
  return Vec2{f * c.x() / c.z(), f * c.y() / c.z()};
}

double CameraModel::distance_m(GroundPoint p) noexcept { return dm::sqrt(Eigen::Vector2d(p.x_m, p.z_m).squaredNorm()); }

double CameraModel::bearingRight_rad(GroundPoint p) noexcept { return dm::atan2(p.x_m, p.z_m); }

}  // namespace ff::camera
