#pragma once
// IBVS parameters (IbvsConfig), declared once (footfollow/core/param.hpp); defaults are the
// member initialisers. target_px is s* in O_i-xy (principal-point origin). Ranges: every value
// alone, with the other defaults, passes IbvsController::create (the target's y' must stay at or
// above min_virtual_y_px; the loader checks that relation). Pure, constexpr. Thread: any.
#include "footfollow/control/ibvs.hpp"
#include "footfollow/core/param.hpp"

namespace ff::control {

template <class V>
constexpr void visitParams(IbvsConfig& c, V&& v) {
  using param::Spec;
  v(c.lambda_v, Spec{"lambda_v", "1/s", 0.01, 10, "IBVS gain on v (paper: 0.6)"});
  v(c.lambda_w, Spec{"lambda_w", "1/s", 0.01, 10, "IBVS gain on w (paper: 1.8)"});
  v(c.min_virtual_y_px, Spec{"min_virtual_y_px", "px", 1, 100, "horizon guard: feet with a smaller virtual y' are not followed"});
  v(c.target_px.x, Spec{"target_x_px", "px", -320, 320, "IBVS target s* x, from the image centre (paper: 0)"});
  v(c.target_px.y, Spec{"target_y_px", "px", -100, 240, "IBVS target s* y, from the image centre, down (paper: 0)"});
}

}  // namespace ff::control
