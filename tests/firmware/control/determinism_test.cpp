// Cross-architecture determinism: a scripted sequence through camera model + IBVS + PBVS + limits,
// hashed bit for bit. The expected hash was produced on x86-64; the aarch64 build (qemu) must give
// the same. If you change a default or a formula on purpose, print the new hash and update it.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "footfollow/camera/camera_model.hpp"
#include "footfollow/control/ibvs.hpp"
#include "footfollow/control/limits.hpp"
#include "footfollow/control/pbvs.hpp"

namespace {
using namespace ff::control;
using ff::camera::CameraModel;
using ff::camera::CameraParams;
using ff::camera::Vec2;

struct Fnv {
  std::uint64_t h = 1469598103934665603ULL;
  void add(double d) {
    std::uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    for (int i = 0; i < 8; ++i) {
      h ^= (b >> (8 * i)) & 0xFFu;
      h *= 1099511628211ULL;
    }
  }
};

TEST(Determinism, ControlChainIsBitIdenticalAcrossArchitectures) {
  CameraParams p;
  p.mount.tilt_rad = ff::camera::degToRad(23.0);  // exercises detmath sin/cos at init
  p.mount.lateral_m = 0.03;
  const CameraModel m = *CameraModel::create(p);
  const IbvsController ibvs = *IbvsController::create(m, IbvsConfig{});
  const PbvsController pbvs = *PbvsController::create(m, PbvsConfig{});
  LimitsConfig pinned; pinned.v_max_mps = 0.9; pinned.brake_decel_mps2 = 0.3;
  Limiter lim = *Limiter::create(pinned);
  Fnv h;
  int ok = 0;
  for (int i = 0; i < 2000; ++i) {
    // Inputs from integer arithmetic only (no libm in the test's inputs either).
    const double x = static_cast<double>((i * 37) % 641) - 320.0 + 0.25 * (i % 4);
    const double y = static_cast<double>((i * 53) % 481) - 240.0 + 0.125 * (i % 8);
    auto a = ibvs.step(Vec2{x, y});
    auto b = pbvs.step(Vec2{x, y});
    if (a) {
      h.add(a->u.v_mps);
      h.add(a->u.w_radps);
      h.add(a->s_v.x);
      h.add(a->s_v.y);
      const LimitedCommand c = lim.apply(a->u, 1.0 / 30.0, FeetDistance{true, CameraModel::distance_m(a->ground)});
      h.add(c.cmd.v_mps);
      h.add(c.cmd.w_radps);
      ++ok;
    } else {
      h.add(static_cast<double>(a.error()));
    }
    if (b) {
      h.add(b->u.v_mps);
      h.add(b->u.w_radps);
      h.add(b->bearing_rad);
    }
  }
  std::printf("control chain hash: 0x%016llx over %d valid steps\n", static_cast<unsigned long long>(h.h), ok);
  EXPECT_GT(ok, 500);
  EXPECT_EQ(h.h, 0x05d7e6c224d81b57ULL);
}

}  // namespace
