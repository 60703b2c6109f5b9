#include "row_tracer.hpp"

#include "footfollow/hal/sim/world/renderer.hpp"

namespace ff::hal::world::detail {
namespace dm = ff::detmath;

RowTracer::RowTracer(const World& world, const Scene& scene, const CameraFrame& cf, double timeScale,
                     const RowScratch& scratch) noexcept
    : il_(world.illumination()), cor_(world.corridor()), sc_(scene), s_(scratch), o_(cf.o), dU_(cf.right) {
  const CorridorConfig& kc = cor_.config();
  x0_ = kc.xBegin_m;
  x1_ = kc.xEnd_m;
  hw_ = 0.5 * kc.width_m;
  hc_ = kc.height_m;
  ts_ = timeScale;
  ceiling_ = kc.ceiling;
}

void RowTracer::selectRows(int va, int vb) noexcept {
  na_ = 0;
  nsa_ = 0;
  for (int i = 0; i < sc_.np; ++i) {
    const ScreenBox& b = sc_.prims[i].box;
    if (vb >= b.v0 && va <= b.v1 && b.u1 >= b.u0) active_[na_++] = i;
  }
  for (int i = 0; i < sc_.ns; ++i) {
    const ScreenBox& b = sc_.shadowBox[i];
    if (vb >= b.v0 && va <= b.v1 && b.u1 >= b.u0) activeSh_[nsa_++] = i;
  }
}

// The corridor box along ray d: the surface hit (0 floor, 1 side wall, 2 end wall, 3 ceiling), its
// distance t and point ph. rowT > 0: the floor distance, tried first without a division.
[[gnu::always_inline]] inline int RowTracer::boxHit(Vec3 d, double rowT, double& t, Vec3& ph) const noexcept {
  const Vec3 o = o_;
  const double x0 = x0_, x1 = x1_, hw = hw_, hc = hc_;
  int surf = -1;
  t = kInf;
  if (rowT > 0.0) {
    t = rowT;
    ph = o + t * d;
    if (ph.x > x0 && ph.x < x1 && ph.y > -hw && ph.y < hw) surf = 0;
  }
  if (surf < 0) {
    t = kInf;
    if (d.z < 0.0) { t = -o.z / d.z; surf = 0; }
    else if (d.z > 0.0) { t = (hc - o.z) / d.z; surf = 3; }
    if (d.y != 0.0) {
      const double ty = ((d.y > 0.0 ? hw : -hw) - o.y) / d.y;
      if (ty > 0.0 && ty < t) { t = ty; surf = 1; }
    }
    if (d.x != 0.0) {
      const double tx = ((d.x > 0.0 ? x1 : x0) - o.x) / d.x;
      if (tx > 0.0 && tx < t) { t = tx; surf = 2; }
    }
    if (surf < 0) { surf = 3; t = 1.0; }
    ph = o + t * d;
  }
  return surf;
}

// Reflectance, shading and label of a side wall (surf 1), the end wall (2) or the ceiling (3).
[[gnu::always_inline]] inline void RowTracer::wallShade(int surf, Vec3 d, Vec3 ph, Rgb& rho, double& shade,
                                                        std::uint8_t& label) const noexcept {
  if (surf == 1) {
    rho = cor_.wallAt(ph.x, ph.z);
    shade = il_.surfaceFactor(Vec3{0.0, d.y > 0.0 ? -1.0 : 1.0, 0.0});
    label = kLabelWall;
  } else if (surf == 2) {
    rho = cor_.wallAt(ph.y, ph.z);
    shade = il_.surfaceFactor(Vec3{d.x > 0.0 ? -1.0 : 1.0, 0.0, 0.0});
    label = kLabelWall;
  } else {
    rho = ceiling_;
    shade = 0.15;
    label = kLabelCeiling;
  }
}

// Ambient occlusion of the floor point (px, py) seen through pixel column u by the active contact
// shadows (soft boxes around the soles); any: some shadow reached it.
[[gnu::always_inline]] inline double RowTracer::contactShadow(double u, double px, double py, bool& any) const noexcept {
  double ao = 1.0;
  for (int i = 0; i < nsa_; ++i) {
    const Shadow& sh = sc_.shadows[activeSh_[i]];
    const ScreenBox& b = sc_.shadowBox[activeSh_[i]];
    if (u < b.u0 || u > b.u1 + 1) continue;
    const double qx = px - sh.centre.x, qy = py - sh.centre.y;
    if (qx * qx + qy * qy > sh.reach2) continue;
    double lx = sh.c * qx + sh.s * qy, ly = -sh.s * qx + sh.c * qy;
    lx = dm::absd(lx) - sh.hl;
    ly = dm::absd(ly) - sh.hw;
    lx = lx > 0.0 ? lx : 0.0;
    ly = ly > 0.0 ? ly : 0.0;
    const double d2 = lx * lx + ly * ly;
    if (d2 >= sh.R2) continue;
    const double wnd = 1.0 - d2 / sh.R2;
    ao = ao - sh.strength * sh.sigma2 / (sh.sigma2 + d2) * wnd * wnd;
    any = true;
  }
  return ao;
}

std::uint8_t RowTracer::trace(double u, Vec3 d, double rowT, float out3[3]) const noexcept {
  double t;
  Vec3 ph;
  const int surf = boxHit(d, rowT, t, ph);
  Hit hit;
  hit.t = t;
  if (na_ > 0) {
    const double dd = dot(d, d);
    for (int k = 0; k < na_; ++k) {
      const Prim& p = sc_.prims[active_[k]];
      if (u < p.box.u0 || u > p.box.u1 + 1) continue;
      if (p.kind == Prim::kBox) hitBox(p, o_, d, hit);
      else hitCylinder(p, o_, d, dd, hit);
    }
  }
  Rgb rho;
  double shade;
  std::uint8_t label;
  if (hit.found) {
    ph = o_ + hit.t * d;
    rho = hit.rho;
    shade = il_.surfaceFactor(hit.n);
    // Occlusion near the floor (the floor and the other foot hide part of the sky).
    shade = shade * (1.0 - 0.35 / (1.0 + (ph.z * ph.z) * (1.0 / 0.0064)));
    label = hit.label;
  } else if (surf == 0) {
    rho = cor_.floorAt(ph.x, ph.y);
    bool any = false;
    const double ao = contactShadow(u, ph.x, ph.y, any);
    shade = ao > 0.05 ? ao : 0.05;
    label = kLabelFloor;
  } else {
    wallShade(surf, d, ph, rho, shade, label);
  }
  const double k = shade * il_.spatial(ph.x) * ts_;
  out3[0] = static_cast<float>(rho.r * k);
  out3[1] = static_cast<float>(rho.g * k);
  out3[2] = static_cast<float>(rho.b * k);
  return label;
}

void RowTracer::traceRow(Vec3 dRow, double rowT, double uOff, int step, int n, float* rgb, std::uint8_t* lrow) noexcept {
  const Row r{dRow, rowT, uOff, step, n, rgb, lrow};
  if (rowT > 0.0) {
    floorPass(r);
  } else {
    for (int j = 0; j < n; ++j) generalRay(r, j);
  }
  if (na_ > 0) personPass(r);
  if (nsa_ > 0) shadowPass(r);
}

// Any ray: the reference's corridor-box intersection and shading (walls, ceiling, floor seen from
// outside the corridor); the floor's ao stays 1 until a shadow applies (shadowPass).
[[gnu::noinline]] void RowTracer::generalRay(const Row& r, int j) noexcept {
  const Vec3 d = r.dRow + (static_cast<double>(r.step * j) + r.uOff) * dU_;
  double t;
  Vec3 ph;
  const int surf = boxHit(d, r.rowT, t, ph);
  s_.rayT[j] = t;
  s_.surf[j] = surf;
  Rgb rho;
  double shade;
  std::uint8_t label;
  if (surf == 0) {
    s_.floorX[j] = ph.x;
    s_.floorY[j] = ph.y;
    rho = cor_.floorAt(ph.x, ph.y);
    shade = 1.0;
    label = kLabelFloor;
  } else {
    wallShade(surf, d, ph, rho, shade, label);
  }
  const double k = shade * il_.spatial(ph.x) * ts_;
  float* o3 = r.rgb + 3 * j;
  o3[0] = static_cast<float>(rho.r * k);
  o3[1] = static_cast<float>(rho.g * k);
  o3[2] = static_cast<float>(rho.b * k);
  if (r.lrow != nullptr) r.lrow[j] = label;
}

// Floor rays (most of the image): the arithmetic of generalRay(), component by component
// (d = dRow + u dU, p = o + rowT d), without the box intersection; other rays go to generalRay().
void RowTracer::floorPass(const Row& r) noexcept {
  const double ox = o_.x, oy = o_.y, rx = r.dRow.x, ry = r.dRow.y, ux = dU_.x, uy = dU_.y;
  const double x0 = x0_, x1 = x1_, hw = hw_, ts = ts_, rowT = r.rowT, uOff = r.uOff;
  const int step = r.step, n = r.n;
  double* fX = s_.floorX;
  double* fY = s_.floorY;
  double* rayT = s_.rayT;
  std::int32_t* surfRow = s_.surf;  // not a char type: its stores cannot alias the texture tables
  float* rgb = r.rgb;
  for (int j = 0; j < n; ++j) {
    const double uu = static_cast<double>(step * j) + uOff;
    const double px = ox + rowT * (rx + uu * ux), py = oy + rowT * (ry + uu * uy);
    if (!(px > x0 && px < x1 && py > -hw && py < hw)) [[unlikely]] {
      generalRay(r, j);
      continue;
    }
    rayT[j] = rowT;
    surfRow[j] = 0;
    fX[j] = px;
    fY[j] = py;
    const Rgb rho = cor_.floorAt(px, py);
    const double k = il_.spatial(px) * ts;  // shade 1 (ao = 1 until a shadow applies)
    float* o3 = rgb + 3 * j;
    o3[0] = static_cast<float>(rho.r * k);
    o3[1] = static_cast<float>(rho.g * k);
    o3[2] = static_cast<float>(rho.b * k);
  }
  if (r.lrow != nullptr)  // labels after the loop (byte stores would force reloads of the tables' state)
    for (int j = 0; j < n; ++j)
      if (surfRow[j] == 0) r.lrow[j] = kLabelFloor;
}

// Ray range [ja, jb] whose pixel column step j lies in [lo, hi + 1] (the reference's test).
void RowTracer::rays(const Row& r, int lo, int hi, int& ja, int& jb) const noexcept {
  const int a = lo < 0 ? 0 : lo, b = hi + 1;
  ja = (a + r.step - 1) / r.step;
  jb = b < 0 ? -1 : b / r.step;
  if (jb > r.n - 1) jb = r.n - 1;
}

// The person primitives, only for the rays inside the union of the active ones' image bounds.
void RowTracer::personPass(const Row& r) noexcept {
  int jLo = r.n, jHi = -1;
  for (int k = 0; k < na_; ++k) {
    const ScreenBox& b = sc_.prims[active_[k]].box;
    int ja = 0, jb = -1;
    rays(r, b.u0, b.u1, ja, jb);
    jLo = ja < jLo ? ja : jLo;
    jHi = jb > jHi ? jb : jHi;
  }
  for (int j = jLo; j <= jHi; ++j) {
    const int u = r.step * j;
    const Vec3 d = r.dRow + (static_cast<double>(u) + r.uOff) * dU_;
    const double dd = dot(d, d);
    Hit hit;
    hit.t = s_.rayT[j];
    for (int k = 0; k < na_; ++k) {
      const Prim& p = sc_.prims[active_[k]];
      if (u < p.box.u0 || u > p.box.u1 + 1) continue;
      if (p.kind == Prim::kBox) hitBox(p, o_, d, hit);
      else hitCylinder(p, o_, d, dd, hit);
    }
    if (!hit.found) continue;
    const Vec3 ph = o_ + hit.t * d;
    double shade = il_.surfaceFactor(hit.n);
    shade = shade * (1.0 - 0.35 / (1.0 + (ph.z * ph.z) * (1.0 / 0.0064)));
    const double k = shade * il_.spatial(ph.x) * ts_;
    float* o3 = r.rgb + 3 * j;
    o3[0] = static_cast<float>(hit.rho.r * k);
    o3[1] = static_cast<float>(hit.rho.g * k);
    o3[2] = static_cast<float>(hit.rho.b * k);
    if (r.lrow != nullptr) r.lrow[j] = hit.label;
    s_.surf[j] = 4;
  }
}

// The contact shadows, only on the floor rays inside the union of the active ones' image bounds.
void RowTracer::shadowPass(const Row& r) noexcept {
  int jLo = r.n, jHi = -1;
  for (int k = 0; k < nsa_; ++k) {
    const ScreenBox& b = sc_.shadowBox[activeSh_[k]];
    int ja = 0, jb = -1;
    rays(r, b.u0, b.u1, ja, jb);
    jLo = ja < jLo ? ja : jLo;
    jHi = jb > jHi ? jb : jHi;
  }
  for (int j = jLo; j <= jHi; ++j) {
    if (s_.surf[j] != 0) continue;
    const int u = r.step * j;
    const double px = s_.floorX[j], py = s_.floorY[j];
    bool any = false;
    const double ao = contactShadow(u, px, py, any);
    if (!any) continue;
    const double shade = ao > 0.05 ? ao : 0.05;
    const Rgb rho = cor_.floorAt(px, py);
    const double k = shade * il_.spatial(px) * ts_;
    float* o3 = r.rgb + 3 * j;
    o3[0] = static_cast<float>(rho.r * k);
    o3[1] = static_cast<float>(rho.g * k);
    o3[2] = static_cast<float>(rho.b * k);
  }
}

}  // namespace ff::hal::world::detail
