#pragma once
// Private to the renderer: one frame's scene (the people's boxes and cylinders at mid-exposure with
// conservative image bounds, and the soft contact shadows of the shoes) and the ray tests against
// its primitives. Thread: one owner. Deterministic: yes. No allocation (fixed arrays).
#include <array>
#include <cstdint>

#include "footfollow/hal/sim/world/camera_rig.hpp"
#include "footfollow/hal/sim/world/world.hpp"
#include "footfollow/hal/sim/world/world_capacity.hpp"

namespace ff::hal::world::detail {

constexpr double kInf = 1e30;

struct ScreenBox {  // image bounds in pixels (inclusive); empty if u1 < u0
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;
};

struct Prim {
  enum Kind : std::uint8_t { kBox, kCyl } kind = kBox;
  std::uint8_t label = 0;
  Rgb rho;
  // box
  Vec3 base;
  double c = 1.0, s = 0.0, hl = 0.0, hw = 0.0, ht = 0.0, sole = 0.0;
  Rgb soleRho;
  // cylinder
  Vec3 a, ba;
  double baba = 1.0, r = 0.0;
  ScreenBox box;
};

struct Shadow {  // soft contact shadow of one shoe on the floor
  Vec2 centre;
  double c = 1.0, s = 0.0, hl = 0.0, hw = 0.0;
  double sigma2 = 0.0, R2 = 0.0, strength = 0.0, reach2 = 0.0;
};

struct Hit {
  double t = kInf;
  Vec3 n;
  Rgb rho;
  std::uint8_t label = 0;
  bool found = false;
};

struct Scene {
  std::array<Prim, kMaxPrimitives> prims{};
  std::array<Shadow, 2 * kMaxPersons> shadows{};
  std::array<ScreenBox, 2 * kMaxPersons> shadowBox{};  // image bounds of the shadows' floor squares
  int np = 0, ns = 0;
};

// Poses every person at tmid_s and fills `scene` for a w x h image seen from `cf`; returns the
// target's (person 0) pose.
PersonPose buildScene(Scene& scene, const World& world, const CameraRig& rig, const CameraFrame& cf, int w, int h,
                      double tmid_s) noexcept;

// Ray o + t d against an open cylinder (a, a + ba, radius r); d need not be unit; dd = d.d.
inline bool hitCylinder(const Prim& p, Vec3 o, Vec3 d, double dd, Hit& h) {
  const Vec3 oc = o - p.a;
  const double bard = dot(p.ba, d), baoc = dot(p.ba, oc);
  const double k2 = p.baba * dd - bard * bard;
  if (k2 < 1e-12) return false;
  const double k1 = p.baba * dot(oc, d) - baoc * bard;
  const double k0 = p.baba * dot(oc, oc) - baoc * baoc - p.r * p.r * p.baba;
  const double disc = k1 * k1 - k2 * k0;
  if (disc < 0.0) return false;
  const double t = (-k1 - detmath::sqrt(disc)) / k2;
  if (t <= 0.0 || t >= h.t) return false;
  const double y = baoc + t * bard;
  if (y <= 0.0 || y >= p.baba) return false;
  h.t = t;
  h.n = (1.0 / p.r) * (oc + t * d - (y / p.baba) * p.ba);
  h.rho = p.rho;
  h.label = p.label;
  h.found = true;
  return true;
}

// Ray o + t d against a yawed shoe box (slab test in the box frame).
inline bool hitBox(const Prim& p, Vec3 o, Vec3 d, Hit& h) {
  const Vec3 q = o - p.base;
  const double lo[3] = {p.c * q.x + p.s * q.y, -p.s * q.x + p.c * q.y, q.z};
  const double ld[3] = {p.c * d.x + p.s * d.y, -p.s * d.x + p.c * d.y, d.z};
  const double mn[3] = {-p.hl, -p.hw, 0.0}, mx[3] = {p.hl, p.hw, p.ht};
  double tn = -kInf, tf = kInf;
  int axis = 0;
  double sign = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (ld[i] == 0.0) {
      if (lo[i] < mn[i] || lo[i] > mx[i]) return false;
      continue;
    }
    const double inv = 1.0 / ld[i];
    double t0 = (mn[i] - lo[i]) * inv, t1 = (mx[i] - lo[i]) * inv;
    double sg = -1.0;  // entering through the min face
    if (t0 > t1) { const double tmp = t0; t0 = t1; t1 = tmp; sg = 1.0; }
    if (t0 > tn) { tn = t0; axis = i; sign = sg; }
    if (t1 < tf) tf = t1;
    if (tn > tf) return false;
  }
  if (tn <= 0.0 || tn >= h.t) return false;
  h.t = tn;
  if (axis == 0) h.n = {sign * p.c, sign * p.s, 0.0};
  else if (axis == 1) h.n = {-sign * p.s, sign * p.c, 0.0};
  else h.n = {0.0, 0.0, sign};
  const double z = lo[2] + tn * ld[2];
  h.rho = z < p.sole ? p.soleRho : p.rho;
  h.label = p.label;
  h.found = true;
  return true;
}

}  // namespace ff::hal::world::detail
