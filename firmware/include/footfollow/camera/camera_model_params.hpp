#pragma once
// The camera model's parameters (Intrinsics, Mount), declared once (footfollow/core/param.hpp).
// Defaults are the member initialisers. Users write the tilt in degrees (scale to tilt_rad) and
// the forward offset as offset_x_m. Ranges: every value alone, with the other defaults, passes
// CameraModel::create and the IBVS horizon guard (the image centre's ground point must give
// y' >= control.min_virtual_y_px: f_px >= 100, tilt >= 5 deg, offset_x_m >= -0.5 m).
// Pure, constexpr. Thread: any.
#include "footfollow/camera/camera_model.hpp"
#include "footfollow/core/capacity.hpp"
#include "footfollow/core/param.hpp"

namespace ff::camera {

template <class V>
constexpr void visitParams(Intrinsics& c, V&& v) {
  using param::Spec;
  v(c.f_px, Spec{"f_px", "px", 100, 5000, "focal length"});
  v(c.cx_px, Spec{"cx_px", "px", 0, cap::kMaxImageWidth_px - 0.5, "principal point x, top-left origin (< width_px)"});
  v(c.cy_px, Spec{"cy_px", "px", 0, cap::kMaxImageHeight_px - 0.5, "principal point y, top-left origin (< height_px)"});
}

template <class V>
constexpr void visitParams(Mount& c, V&& v) {
  using param::Spec;
  v(c.height_m, Spec{"height_m", "m", 0.06, 2.0, "optical centre above the floor (H)"});
  v(c.tilt_rad, Spec{"tilt_deg", "deg", 5, 80, "downward camera tilt", param::kRadPerDeg});
  v(c.forward_m, Spec{"offset_x_m", "m", -0.5, 1.0, "optical centre ahead of the wheel-axle centre"});
  v(c.lateral_m, Spec{"lateral_m", "m", -0.5, 0.5, "optical centre right of the wheel-axle centre"});
}

}  // namespace ff::camera
