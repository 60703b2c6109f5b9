#pragma once
// The simulation commands' options (simulate, experiment): which configuration the simulated robot
// runs, and shortcuts for the [sim] and [tracker] keys. By default the robot's own configuration
// files, platform/config/robot.toml then platform/config/sim-robot.toml (the documented lines in
// which the simulated robot differs); --config replaces that list; --set KEY=VALUE and the
// shortcuts change single keys with the loader's own checks.
//   --config FILE (repeatable)   --set KEY=VALUE (repeatable)
//   --method hprime|rgb  -> tracker.feature        --seed S       -> sim.seed
//   --profile NAME       -> sim.light_profile      --duration S   -> sim.duration_s
//   --shoes world|navy   -> sim.shoes              --nominal      -> sim.vary = false
//   --distractors        -> sim.distractors        --block N      -> sim.geometry_block_px
// Thread: the tool's main thread. Allocates.
#include <string>
#include <vector>

#include "footfollow/platform/config.hpp"

namespace ff::tool {

struct SimOptions {
  std::vector<std::string> configs;   // empty: the defaults above
  std::vector<std::string> settings;  // KEY=VALUE, in order (shortcuts become settings too)
};

// The default configuration files (robot.toml, sim-robot.toml) of this build.
[[nodiscard]] std::vector<std::string> defaultSimConfigs();
// If argv[i] is one of the options above, consumes it (and its value) and returns true; a bad
// value sets err. Unknown options return false with err empty.
[[nodiscard]] bool takeSimOption(int argc, char** argv, int& i, SimOptions& o, std::string& err);
// The configuration the simulated robot runs: files, then the settings, then the relations check.
[[nodiscard]] platform::ConfigResult simConfig(const SimOptions& o);
// Help text of the options above.
[[nodiscard]] const char* simOptionsHelp();
[[nodiscard]] const char* methodTag(track::Method m);

}  // namespace ff::tool
