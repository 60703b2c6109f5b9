#pragma once
// CameraRig: the world's own camera geometry, a pinhole camera on the robot tilted down (no roll).
// It is deliberately separate from the firmware's camera model (ff::camera::CameraParams, the same
// parameter meanings): the world renders with the camera the robot really has, so a wrong model in
// the firmware shows up in the world as it would on a robot.
//   f_px                focal length (px)
//   cx_px, cy_px        principal point in core image coordinates (top-left origin, pixel centres
//                       at integers)
//   height_m            optical centre above the floor
//   tilt_rad            optical axis below the horizontal, in [0, 1.4]
//   forward_m           optical centre ahead of the axle centre
//   lateral_m           optical centre right of the axle centre
// Camera frame (in the world frame, see cameraFrame()): o the optical centre, fwd the optical axis,
// right the image x axis, down the image y axis; all unit vectors.
// Thread: any (pure functions). Deterministic: yes (detmath only). No allocation.
#include "footfollow/core/result.hpp"
#include "footfollow/hal/sim/world/geometry.hpp"

namespace ff::hal::world {

struct CameraRig {
  double f_px = 500.0;                   // VGA webcam, ~65 deg horizontal field of view
  double cx_px = 319.5;                  // the centre of a 640x480 image
  double cy_px = 239.5;
  double height_m = 0.35;
  double tilt_rad = 0.3490658503988659;  // 20 deg
  double forward_m = 0.20;
  double lateral_m = 0.0;
};

// nullptr if the rig is usable, else what is wrong: f in [50, 5000] px, finite principal point,
// height in (0.05, 3] m, tilt in [0, 1.4] rad, |forward|, |lateral| <= 2 m.
[[nodiscard]] const char* rigProblem(const CameraRig& rig) noexcept;

struct CameraFrame {  // camera centre and axes in the world frame
  Vec3 o, right, down, fwd;
};
// The camera frame for the robot at `robot` (axle centre on the floor, heading theta).
[[nodiscard]] CameraFrame cameraFrame(const CameraRig& rig, const Pose2& robot) noexcept;

// A world point in camera coordinates: x along right, y along down, z along fwd (depth), metres.
[[nodiscard]] constexpr Vec3 toCamera(const CameraFrame& cf, Vec3 p_world) noexcept {
  const Vec3 q = p_world - cf.o;
  return Vec3{dot(q, cf.right), dot(q, cf.down), dot(q, cf.fwd)};
}
// Pinhole projection of camera coordinates c (c.z > 0) to pixels (u, v).
[[nodiscard]] constexpr Vec2 pixelOf(const CameraRig& rig, Vec3 c) noexcept {
  return Vec2{rig.cx_px + rig.f_px * c.x / c.z, rig.cy_px + rig.f_px * c.y / c.z};
}
// Pixel (u, v) of a world point; Fault::kNearHorizon if it is less than 1 mm in front of the camera.
[[nodiscard]] Result<Vec2> projectPx(const CameraRig& rig, const CameraFrame& cf, Vec3 p_world) noexcept;
// Direction (not unit) of the ray through pixel (0, 0); the ray through (u, v) is
// (rayDir00 + v down) + u right.
[[nodiscard]] constexpr Vec3 rayDir00(const CameraRig& rig, const CameraFrame& cf) noexcept {
  return rig.f_px * cf.fwd - rig.cx_px * cf.right - rig.cy_px * cf.down;
}

}  // namespace ff::hal::world
