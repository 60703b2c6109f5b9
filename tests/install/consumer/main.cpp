// Uses the installed core: H' of one colour (fast path vs reference) and one IBVS command (the
// camera model's and the controller's headers use Eigen: the package must bring it).
#include <cstdio>

#include "footfollow/camera/camera_model.hpp"
#include "footfollow/colour/hprime_fast.hpp"
#include "footfollow/colour/hprime_reference.hpp"
#include "footfollow/control/ibvs.hpp"

int main() {
  const auto fast = ff::colour::hprimeBinFast(20, 30, 90);
  std::printf("hprime bin of (20,30,90): %u via %s\n", static_cast<unsigned>(fast), ff::colour::hprimeSimdTarget());
  const auto model = ff::camera::CameraModel::create(ff::camera::CameraParams{});
  if (!model) return 1;
  const auto ibvs = ff::control::IbvsController::create(*model, ff::control::IbvsConfig{});
  if (!ibvs) return 1;
  const auto out = ibvs->step(ff::camera::Vec2{20.0, 60.0});
  if (!out) return 1;
  std::printf("ibvs command for s = (20, 60) px: v %.4f m/s, w %.4f rad/s\n", out->u.v_mps, out->u.w_radps);
  return fast < 1000 ? 0 : 1;
}
