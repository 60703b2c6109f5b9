#pragma once
// Scenarios of the closed loop: the world a following run happens in, derived from a seed.
// The base is the paper's corridor (world::defaultWorldConfig(): Fig. 7 light, 27.4 -> 1.8 lx,
// a person in dark-blue trousers walking ~1 m/s with two gentle turns and one stop), changed so
// the robot can acquire the person as the firmware does it (background difference): the person
// stands far ahead (its feet above the rows searched for a newcomer) while the robot learns the
// background, walks up to the robot, stands, turns round and walks down the corridor. Per-trial variation from the seed (the same
// for every method): walking speeds U(0.8, 1.2) m/s per leg, lateral path offsets U(-0.25, 0.25) m
// at each waypoint, the stop position and dwell, the start offset, and every noise seed (camera,
// light sensor, particle filters). The camera, corridor and light are never changed per method.
// Thread: any. Deterministic: yes (Pcg32). No allocation.
#include <cstdint>

#include "footfollow/hal/sim/world/world.hpp"

namespace ff::platform::sim {
namespace world = ff::hal::world;

// kDeep: the paper's Fig. 7 shape along the corridor, but down to 0.2 lx instead of 1.8 lx, so a
// method that still follows at 1.8 lx shows where it does break.
enum class LightProfile : std::uint8_t { kPaper, kRamp, kConstant, kStep, kFlicker, kDeep };
// "paper" | "ramp" | "constant" | "step" | "flicker" | "deep"; false for an unknown name.
[[nodiscard]] bool parseLightProfile(const char* name, LightProfile& out) noexcept;
[[nodiscard]] const char* lightProfileName(LightProfile p) noexcept;

// The followed person's shoes. kWorld keeps the world's default (brown leather, whose hue is
// that of the beige vinyl floor); kNavy gives dark-blue shoes like the trousers. Applies to every
// method alike.
enum class Shoes : std::uint8_t { kWorld, kNavy };

struct ScenarioConfig {
  std::uint64_t seed = 1;
  LightProfile light = LightProfile::kPaper;
  bool vary = true;            // false: the nominal path and speeds (seed still sets the noise)
  bool distractors = false;
  Shoes shoes = Shoes::kWorld;
  double startDelay_s = 2.0;   // the person waits far ahead (robot armed at 0.5 s)
};

// The world of one run. The person's walk ends at x ~ 30 m (in the dark part: 1.8 lx).
[[nodiscard]] world::WorldConfig scenarioWorld(const ScenarioConfig& c) noexcept;
// Time at which the person stops for good (end of the walk) in that world.
[[nodiscard]] double scenarioWalkEnd_s(const world::WorldConfig& w) noexcept;

}  // namespace ff::platform::sim
