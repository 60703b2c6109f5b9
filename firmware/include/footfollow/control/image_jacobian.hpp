#pragma once
// Image Jacobian of the virtual horizontal camera (paper eq. 4), derived from eq. 1-3:
//   s' = [x', y'] = f [X'/Z', H/Z'],  d/dt [X', Z'] = [Z' w, -v - X' w]   (eq. 2)
//   J = [ x'y'/(fH)   (f^2 + x'^2)/f ]
//       [ y'^2/(fH)   x'y'/f         ]     <- J22 corrected: the paper prints x'y'/(fH)
// det J = -y'^2 / H: singular only at y' = 0 (the horizon). See docs/control.md.
// Units: s' in px, f in px, H in m; column 1 in px/m (per m/s of v), column 2 in px/rad.
// Mat2 names the entries as eq. 4 does (a_ij); the arithmetic is Eigen's fixed-size 2x2 (no heap,
// unvectorised: see camera_model.hpp). eigen()/fromEigen() convert.
// Thread: any. Deterministic: yes. No allocation.
#include <Eigen/Core>

#include "footfollow/camera/camera_model.hpp"

namespace ff::control {

using camera::Vec2;

[[nodiscard]] inline Eigen::Vector2d toEigen(Vec2 v) noexcept { return Eigen::Vector2d(v.x, v.y); }
[[nodiscard]] inline Vec2 fromEigen(const Eigen::Vector2d& v) noexcept { return Vec2{v.x(), v.y()}; }

struct Mat2 {
  double a11 = 0.0, a12 = 0.0, a21 = 0.0, a22 = 0.0;

  [[nodiscard]] Eigen::Matrix2d eigen() const noexcept { return (Eigen::Matrix2d() << a11, a12, a21, a22).finished(); }
  [[nodiscard]] static Mat2 fromEigen(const Eigen::Matrix2d& m) noexcept { return Mat2{m(0, 0), m(0, 1), m(1, 0), m(1, 1)}; }

  [[nodiscard]] constexpr double det() const noexcept { return a11 * a22 - a12 * a21; }
  [[nodiscard]] Vec2 operator*(Vec2 v) const noexcept { return control::fromEigen(eigen() * toEigen(v)); }
  [[nodiscard]] Mat2 operator*(const Mat2& b) const noexcept { return fromEigen(eigen() * b.eigen()); }
};

// J at the virtual feature s' = (x', y').
[[nodiscard]] inline Eigen::Matrix2d imageJacobianMatrix(Vec2 s_v, double f_px, double H_m) noexcept {
  const double x = s_v.x, y = s_v.y;
  return (Eigen::Matrix2d() << x * y / (f_px * H_m), (f_px * f_px + x * x) / f_px,
                               y * y / (f_px * H_m), x * y / f_px).finished();
}
[[nodiscard]] inline Mat2 imageJacobian(Vec2 s_v, double f_px, double H_m) noexcept {
  return Mat2::fromEigen(imageJacobianMatrix(s_v, f_px, H_m));
}

// J^-1 in closed form: adj(J) / det J with det J = -y'^2/H (exact form, not the rounded
// a11 a22 - a12 a21). Caller guarantees y' != 0 (the IBVS horizon guard).
[[nodiscard]] inline Eigen::Matrix2d imageJacobianInverseMatrix(Vec2 s_v, double f_px, double H_m) noexcept {
  const Eigen::Matrix2d j = imageJacobianMatrix(s_v, f_px, H_m);
  const double inv_det = -H_m / (s_v.y * s_v.y);
  return (Eigen::Matrix2d() << j(1, 1), -j(0, 1), -j(1, 0), j(0, 0)).finished() * inv_det;
}
[[nodiscard]] inline Mat2 imageJacobianInverse(Vec2 s_v, double f_px, double H_m) noexcept {
  return Mat2::fromEigen(imageJacobianInverseMatrix(s_v, f_px, H_m));
}

}  // namespace ff::control
