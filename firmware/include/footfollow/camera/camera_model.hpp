#pragma once
// Camera model: intrinsics + mount, and the conversions of paper §2 between the tilted camera
// O-XYZ (image O_i-xy) and the virtual horizontal camera O'-X'Y'Z' (image O'_i-x'y') at the axle.
//
//   side view (X' into the page)                    frames, all right-handed, Y down:
//
//     O' (virtual, above axle)   O (real camera)      O'-X'Y'Z': origin above the axle centre at the
//      *-------------> Z'        *                     camera's height H; Z' forward, X' right,
//      |     forward_m           |\  tilt_rad          Y' down (the ground is the plane Y' = H).
//      | H = height_m            | \  optical axis     O-XYZ: the real camera, at (lateral_m, 0,
//      v Y'                      |  \                  forward_m) in O'-X'Y'Z', rotated down by
//   ===#=========================#===*===== ground     tilt_rad about X. Image O_i-xy: origin at
//    axle                             P (feet)         the principal point, x right, y down (px).
//
// A pixel of the tilted camera is cast as a ray to the ground plane (the feet are on the ground),
// giving P = [X', H, Z'] in O'-X'Y'Z'; the virtual camera (same f) projects it by eq. 3:
// x' = f X'/Z', y' = f H/Z'. The target s* (the tilted image centre) goes the same way.
// The geometry uses Eigen's fixed-size types (no heap); Eigen is built with EIGEN_DONT_VECTORIZE
// (cmake/FootfollowFirmware.cmake) so products round the same on every architecture.
// Units: pixels (px), metres (m), radians (rad). Thread: any (immutable after create()).
// Deterministic: yes (ff::detmath and Eigen's unvectorised +, -, *, /). No allocation.
#include <Eigen/Core>

#include "footfollow/core/result.hpp"

namespace ff::camera {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

// A point on the ground in the axle frame: x_m = X' (right), z_m = Z' (forward).
struct GroundPoint {
  double x_m = 0.0;
  double z_m = 0.0;
};

struct Intrinsics {
  double f_px = 500.0;    // focal length; VGA webcam with ~65 deg horizontal field of view
  double cx_px = 319.5;   // principal point, in core image coordinates (top-left origin,
  double cy_px = 239.5;   // pixel centres at integers): the centre of a 640x480 image
};

struct Mount {
  double height_m = 0.35;                  // optical centre above the ground (= H of eq. 1-3)
  double tilt_rad = 0.3490658503988659;    // 20 deg downward
  double forward_m = 0.20;                 // optical centre ahead of the axle centre
  double lateral_m = 0.0;                  // optical centre right of the axle centre
};

struct CameraParams {
  Intrinsics intrinsics;
  Mount mount;
};

class CameraModel {
 public:
  // Validates: f in [50, 5000] px, height in (0.05, 3] m, tilt in [0, 80] deg, |offsets| <= 2 m,
  // all finite. Fault::kBadArgument otherwise.
  [[nodiscard]] static Result<CameraModel> create(const CameraParams& p) noexcept;

  [[nodiscard]] const CameraParams& params() const noexcept { return p_; }
  [[nodiscard]] double f_px() const noexcept { return p_.intrinsics.f_px; }
  // H of eq. 1-4: the height of the virtual camera above the ground (= the real camera's height).
  [[nodiscard]] double H_m() const noexcept { return p_.mount.height_m; }

  // Core image coordinates (top-left origin) -> O_i-xy (principal-point origin). Exact.
  [[nodiscard]] Vec2 centred(double u_px, double v_px) const noexcept;

  // Ray of a centred pixel to the ground, in the axle frame. Fault::kNearHorizon if the ray does
  // not meet the ground at least kMinRayDown below the horizon or meets it behind the axle
  // (Z' < kMinGroundZ_m); Fault::kBadArgument for a non-finite pixel.
  [[nodiscard]] Result<GroundPoint> groundFromCentred(Vec2 xy_px) const noexcept;
  // Eq. 3 with the virtual camera. Fault::kNearHorizon if Z' < kMinGroundZ_m.
  [[nodiscard]] Result<Vec2> virtualFromGround(GroundPoint p) const noexcept;
  // The two above composed: s (O_i-xy) -> s' (O'_i-x'y').
  [[nodiscard]] Result<Vec2> virtualFromCentred(Vec2 xy_px) const noexcept;
  // s*' : the tilted image centre (0, 0) converted; the reference of e' = s' - s*' (eq. 5-6).
  [[nodiscard]] Vec2 virtualTarget() const noexcept { return target_v_; }
  // The ground point seen at the image centre (where the optical axis meets the ground).
  [[nodiscard]] GroundPoint targetGround() const noexcept { return target_g_; }
  // Inverse of groundFromCentred: where a ground point appears in the tilted image (used by the
  // simulated "true" world). Fault::kNearHorizon if the point is behind the camera.
  [[nodiscard]] Result<Vec2> centredFromGround(GroundPoint p) const noexcept;

  // Horizontal distance from the axle centre to a ground point, and its bearing (rad, positive
  // to the RIGHT, i.e. toward +X').
  [[nodiscard]] static double distance_m(GroundPoint p) noexcept;
  [[nodiscard]] static double bearingRight_rad(GroundPoint p) noexcept;

  static constexpr double kMinRayDown = 1e-3;   // ray's downward component / f, below horizon
  static constexpr double kMinGroundZ_m = 0.05;

 private:
  CameraModel() = default;
  CameraParams p_{};
  // Columns: the camera's axes X, Y, Z in the axle frame (a rotation by tilt_rad about X).
  Eigen::Matrix3d camera_to_axle_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin_m_ = Eigen::Vector3d::Zero();  // optical centre in the axle frame
  Vec2 target_v_{};
  GroundPoint target_g_{};
};

// Degrees to radians (exact constant, deterministic).
constexpr double degToRad(double deg) noexcept { return deg * (3.14159265358979323846264338327950288 / 180.0); }

}  // namespace ff::camera
