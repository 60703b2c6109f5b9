#pragma once
// State-machine parameters (StateMachineConfig), declared once (footfollow/core/param.hpp);
// defaults are the member initialisers. Times are written in ms (scaled to the _ns fields).
// Pure, constexpr. Thread: any.
#include "footfollow/core/param.hpp"
#include "footfollow/follow/state_machine.hpp"

namespace ff::follow {

template <class V>
constexpr void visitParams(StateMachineConfig& c, V&& v) {
  using param::Spec;
  using param::kNsPerMs;
  v(c.acquire_frames, Spec{"acquire_frames", "frames", 1, 100, "K: consistent detections before FOLLOW"});
  v(c.acquire_miss_frames, Spec{"acquire_miss_frames", "frames", 0, 100, "ACQUIRE -> STANDBY after more misses in a row"});
  v(c.confidence_threshold, Spec{"confidence_threshold", "", 0, 1, "tracker confidence below this is low"});
  v(c.lost_after_ns, Spec{"lost_timeout_ms", "ms", 50, 10000, "T: low confidence this long means LOST", kNsPerMs});
  v(c.reacquire_frames, Spec{"reacquire_frames", "frames", 1, 100, "M: confirmations near the prediction before leaving LOST"});
  v(c.search_timeout_ns, Spec{"search_timeout_ms", "ms", 100, 600000, "LOST this long stops", kNsPerMs});
  v(c.search_rotation, Spec{"search_rotation", "", 0, 1, "LOST: turn in place once stopped"});
  v(c.low_battery_V, Spec{"low_battery_V", "V", 0, 48, "battery below this (debounced) stops (P3-DX: 12 V lead-acid)"});
  v(c.low_battery_hold_ns, Spec{"low_battery_hold_ms", "ms", 0, 60000, "low-battery debounce", kNsPerMs});
  v(c.rest_v_mps, Spec{"rest_v_mps", "m/s", 0, 0.5, "at rest for re-arm: measured |v| below this"});
  v(c.rest_w_radps, Spec{"rest_w_radps", "rad/s", 0, 1, "... and |w| below this"});
}

}  // namespace ff::follow
