#pragma once
// Private to the renderer: radiance of the rays of one image row. Two tracers with the same
// arithmetic, so the same bits:
//   trace()     the per-pixel reference: one ray against the corridor box, the active person
//               primitives and the contact shadows;
//   traceRow()  the row-pass tracer: (1) the corridor box for every ray (floor rays without a
//               division), (2) the person primitives only for rays inside the union of their image
//               bounds, (3) the contact shadows only on floor rays inside the shadows' bounds.
// Radiance proxy per band: reflectance x shading x illuminance factor (spatial x temporal).
// Thread: one owner. Deterministic: yes. No allocation (the scratch rows are the renderer's).
#include <array>
#include <cstdint>

#include "scene.hpp"

namespace ff::hal::world::detail {

struct RowScratch {  // one image row of rays each
  double* rayT;         // background hit distance
  double* floorX;       // floor hit x, y (floor rays only)
  double* floorY;
  std::int32_t* surf;   // 0 floor, 1 side wall, 2 end wall, 3 ceiling, 4 person
};

class RowTracer {
 public:
  // timeScale: the temporal illuminance factor of this exposure (temporal x mean flicker).
  RowTracer(const World& world, const Scene& scene, const CameraFrame& cf, double timeScale,
            const RowScratch& scratch) noexcept;
  // The primitives and shadows whose image bounds meet rows [va, vb].
  void selectRows(int va, int vb) noexcept;
  // Reference: the ray d through pixel column u. rowT > 0: the floor distance along this row's
  // rays (d_z is constant along an image row since the camera has no roll). Returns the label.
  std::uint8_t trace(double u, Vec3 d, double rowT, float out3[3]) const noexcept;
  // Row pass: rays j = 0..n-1 through column step j + uOff, d = dRow + (step j + uOff) right.
  // rgb: 3 floats per ray; lrow: label per ray (or null).
  void traceRow(Vec3 dRow, double rowT, double uOff, int step, int n, float* rgb, std::uint8_t* lrow) noexcept;

 private:
  struct Row {  // the arguments of one traceRow() call
    Vec3 dRow;
    double rowT, uOff;
    int step, n;
    float* rgb;
    std::uint8_t* lrow;
  };
  int boxHit(Vec3 d, double rowT, double& t, Vec3& ph) const noexcept;
  void wallShade(int surf, Vec3 d, Vec3 ph, Rgb& rho, double& shade, std::uint8_t& label) const noexcept;
  double contactShadow(double u, double px, double py, bool& any) const noexcept;
  void generalRay(const Row& r, int j) noexcept;
  void floorPass(const Row& r) noexcept;
  void personPass(const Row& r) noexcept;
  void shadowPass(const Row& r) noexcept;
  void rays(const Row& r, int lo, int hi, int& ja, int& jb) const noexcept;

  const Illumination& il_;
  const Corridor& cor_;
  const Scene& sc_;
  RowScratch s_;
  Vec3 o_, dU_;
  double x0_, x1_, hw_, hc_, ts_;
  Rgb ceiling_;
  std::array<int, kMaxPrimitives> active_{};
  std::array<int, 2 * kMaxPersons> activeSh_{};
  int na_ = 0, nsa_ = 0;
};

}  // namespace ff::hal::world::detail
