#include "scene.hpp"

#include "footfollow/hal/sim/world/renderer.hpp"

namespace ff::hal::world::detail {
namespace dm = ff::detmath;
namespace {

// Conservative image bounds of the convex hull of pts, grown by a pixel: the whole image if some
// point is (almost) behind the camera, empty if all are.
ScreenBox bound(const CameraRig& rig, const CameraFrame& cf, int w, int h, const Vec3* pts, int n) noexcept {
  double u0 = kInf, u1 = -kInf, v0 = kInf, v1 = -kInf;
  bool anyFront = false, anyBehind = false;
  for (int i = 0; i < n; ++i) {
    const Vec3 c = toCamera(cf, pts[i]);
    if (c.z < 0.02) { anyBehind = true; continue; }
    anyFront = true;
    const Vec2 px = pixelOf(rig, c);
    const double u = px.x, v = px.y;
    u0 = u < u0 ? u : u0; u1 = u > u1 ? u : u1; v0 = v < v0 ? v : v0; v1 = v > v1 ? v : v1;
  }
  if (!anyFront) return ScreenBox{0, -1, 0, -1};
  if (anyBehind) return ScreenBox{0, w - 1, 0, h - 1};
  const auto clampI = [](double v, int hi) { return v < 0.0 ? 0 : (v > hi ? hi : static_cast<int>(v)); };
  ScreenBox b;
  b.u0 = clampI(u0 - 1.0, w - 1); b.u1 = u1 + 1.0 < 0.0 ? -1 : clampI(u1 + 1.0, w - 1);
  b.v0 = clampI(v0 - 1.0, h - 1); b.v1 = v1 + 1.0 < 0.0 ? -1 : clampI(v1 + 1.0, h - 1);
  return b;
}

// The shoe box of one foot (its 8 corners bound it).
void addShoe(Prim& p, const BoxPrim& b, const PersonAppearance& look, std::uint8_t label, const CameraRig& rig,
             const CameraFrame& cf, int w, int h) noexcept {
  p.kind = Prim::kBox;
  p.label = label;
  p.rho = look.shoe;
  p.soleRho = look.sole;
  p.base = b.base;
  p.c = dm::cos(b.yaw_rad); p.s = dm::sin(b.yaw_rad);
  p.hl = b.halfLength_m; p.hw = b.halfWidth_m; p.ht = b.height_m; p.sole = b.soleHeight_m;
  Vec3 pts[8];
  for (int i = 0; i < 8; ++i) {
    const double lx = (i & 1) ? p.hl : -p.hl, ly = (i & 2) ? p.hw : -p.hw, lz = (i & 4) ? p.ht : 0.0;
    pts[i] = {b.base.x + p.c * lx - p.s * ly, b.base.y + p.s * lx + p.c * ly, b.base.z + lz};
  }
  p.box = bound(rig, cf, w, h, pts, 8);
}

// Contact shadow under a shoe: tighter and darker on the floor, wider and fainter as the foot lifts.
void addShadow(Shadow& sh, const Prim& shoe, const BoxPrim& b) noexcept {
  sh.centre = {b.base.x, b.base.y};
  sh.c = shoe.c; sh.s = shoe.s; sh.hl = shoe.hl; sh.hw = shoe.hw;
  const double sigma = 0.03 + 0.5 * b.base.z;
  sh.sigma2 = sigma * sigma;
  sh.R2 = 25.0 * sh.sigma2;
  sh.strength = 0.7 * 0.03 / sigma;
  const double reach = dm::sqrt(shoe.hl * shoe.hl + shoe.hw * shoe.hw) + 5.0 * sigma;
  sh.reach2 = reach * reach;
}

// A leg segment (bound: the cube of side 2r around each end).
void addLeg(Prim& q, const CylinderPrim& cy, const PersonAppearance& look, std::uint8_t label, const CameraRig& rig,
            const CameraFrame& cf, int w, int h) noexcept {
  q.kind = Prim::kCyl;
  q.label = label;
  q.rho = look.trousers;
  q.a = cy.a; q.ba = cy.b - cy.a; q.baba = dot(q.ba, q.ba); q.r = cy.radius_m;
  Vec3 all[16];
  for (int i = 0; i < 8; ++i) {
    const Vec3 e = (i & 1) ? cy.b : cy.a;
    all[i] = {e.x + ((i & 2) ? q.r : -q.r), e.y + ((i & 4) ? q.r : -q.r), e.z - q.r};
    all[8 + i] = {all[i].x, all[i].y, e.z + q.r};
  }
  q.box = bound(rig, cf, w, h, all, 16);
}

}  // namespace

PersonPose buildScene(Scene& sc, const World& world, const CameraRig& rig, const CameraFrame& cf, int w, int h,
                      double tmid) noexcept {
  PersonPose target{};
  sc.np = 0;
  sc.ns = 0;
  for (int pi = 0; pi < world.personCount(); ++pi) {
    const Person& person = world.person(pi);
    const PersonPose pose = person.poseAt(tmid);
    const PersonAppearance& look = person.config().look;
    if (pi == 0) target = pose;
    for (int s = 0; s < 2; ++s) {
      const BoxPrim& b = pose.shoes[s];
      Prim& p = sc.prims[sc.np++];
      addShoe(p, b, look, personLabel(pi, s == 0 ? kLabelLeftShoe : kLabelRightShoe), rig, cf, w, h);
      addShadow(sc.shadows[sc.ns++], p, b);
      for (int leg = 0; leg < 2; ++leg) {
        const CylinderPrim& cy = leg == 0 ? pose.lowerLegs[s] : pose.thighs[s];
        addLeg(sc.prims[sc.np++], cy, look, personLabel(pi, s == 0 ? kLabelLeftLeg : kLabelRightLeg), rig, cf, w, h);
      }
    }
  }
  // Image bounds of the contact shadows (floor squares of half side reach around the centres).
  for (int k = 0; k < sc.ns; ++k) {
    const Shadow& sh = sc.shadows[k];
    const double r = dm::sqrt(sh.reach2);
    const Vec3 pts[4] = {{sh.centre.x - r, sh.centre.y - r, 0.0}, {sh.centre.x + r, sh.centre.y - r, 0.0},
                         {sh.centre.x - r, sh.centre.y + r, 0.0}, {sh.centre.x + r, sh.centre.y + r, 0.0}};
    sc.shadowBox[k] = bound(rig, cf, w, h, pts, 4);
  }
  return target;
}

}  // namespace ff::hal::world::detail
