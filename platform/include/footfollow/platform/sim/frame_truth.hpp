#pragma once
// Ground truth beside one processed frame: where the feet really were in the image and on the
// floor, how far the tracked lowest points and s are from them, the true distance to the person.
// Used only to judge and log a simulated run; nothing of it reaches the program.
// Thread: the simulator's. Deterministic: yes. No allocation.
#include "footfollow/hal/sim/world/illumination.hpp"
#include "footfollow/hal/sim/world/renderer.hpp"
#include "footfollow/platform/firmware_output.hpp"
#include "footfollow/platform/sim/sim_run.hpp"
#include "footfollow/track/feet_tracker.hpp"

namespace ff::platform::sim {

struct FrameTruthInputs {
  const hal::world::RenderedFrame& frame;      // the world camera's frame (truth inside)
  hal::world::Pose2 robot;                     // the base's true pose at capture
  const track::TrackOutput& tracker;           // the tracker's output for this frame
  const FirmwareOutput& out;                   // the firmware output for this frame
  Fault stopReason;                            // the supervisor's latched reason
  const hal::world::Illumination& light;
};

// Everything but frame (sequence), odometry and the sent command, which the caller fills.
[[nodiscard]] FrameRecord frameRecord(const FrameTruthInputs& in, double target_distance_m) noexcept;

}  // namespace ff::platform::sim
