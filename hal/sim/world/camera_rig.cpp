#include "footfollow/hal/sim/world/camera_rig.hpp"

namespace ff::hal::world {
namespace dm = ff::detmath;

const char* rigProblem(const CameraRig& r) noexcept {
  if (!(r.f_px >= 50.0 && r.f_px <= 5000.0) || !dm::isFinite(r.cx_px) || !dm::isFinite(r.cy_px) ||
      !(r.height_m > 0.05 && r.height_m <= 3.0) || !(r.tilt_rad >= 0.0 && r.tilt_rad <= 1.4) ||
      !(dm::absd(r.forward_m) <= 2.0 && dm::absd(r.lateral_m) <= 2.0))
    return "camera rig: f [50,5000] px, height (0.05,3] m, tilt [0,80] deg or offsets out of range";
  return nullptr;
}

CameraFrame cameraFrame(const CameraRig& rig, const Pose2& robot) noexcept {
  const double ct = dm::cos(robot.theta_rad), st = dm::sin(robot.theta_rad);
  const double cti = dm::cos(rig.tilt_rad), sti = dm::sin(rig.tilt_rad);
  const Vec3 f{ct, st, 0.0}, left{-st, ct, 0.0}, up{0.0, 0.0, 1.0};
  CameraFrame cf;
  cf.o = Vec3{robot.x_m, robot.y_m, 0.0} + rig.forward_m * f - rig.lateral_m * left + rig.height_m * up;
  cf.fwd = cti * f - sti * up;
  cf.down = (-sti) * f - cti * up;
  cf.right = -1.0 * left;
  return cf;
}

Result<Vec2> projectPx(const CameraRig& rig, const CameraFrame& cf, Vec3 p) noexcept {
  const Vec3 c = toCamera(cf, p);
  if (!(c.z > 1e-3)) return fail(Fault::kNearHorizon);
  return pixelOf(rig, c);
}

}  // namespace ff::hal::world
