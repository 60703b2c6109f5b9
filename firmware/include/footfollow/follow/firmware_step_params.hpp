#pragma once
// The firmware step's own parameters (FirmwareConfig, FollowLoopConfig besides its parts),
// declared once (footfollow/core/param.hpp); defaults are the member initialisers. The parts
// (camera, IBVS, limits, state machine, tracker) declare theirs next to their structs.
// Pure, constexpr. Thread: any.
#include "footfollow/core/capacity.hpp"
#include "footfollow/core/param.hpp"
#include "footfollow/follow/firmware_step.hpp"
#include "footfollow/follow/follow_loop.hpp"

namespace ff::follow {

template <class V>
constexpr void visitParams(FollowLoopConfig& c, V&& v) {
  v(c.search_w_radps, param::Spec{"search_w_radps", "rad/s", 0, 2, "LOST search turn rate (with search_rotation)"});
}

// consistent_shift_px and reacquire_gate_px (the rest of FirmwareConfig is its parts).
template <class V>
constexpr void visitParams(FirmwareConfig& c, V&& v) {
  using param::Spec;
  v(c.consistent_shift_px, Spec{"consistent_shift_px", "px", 1, cap::kMaxImageWidth_px, "ACQUIRE: the region moved less than this is consistent"});
  v(c.reacquire_gate_px, Spec{"reacquire_gate_px", "px", 1, cap::kMaxImageWidth_px, "LOST: s within this of the last servoed s is near the prediction"});
}

}  // namespace ff::follow
