#pragma once
// --set KEY=VALUE for the simulate and experiment commands: one tracker parameter changed for a
// sensitivity run (the same value for every method and trial). Keys are the config's tracker.*
// keys (docs/config.md, e.g. tracker.exclusion=0.5, tracker.noise.jump_fraction=0.2); the bare
// field name (exclusion=0.5) means tracker.exclusion. Checks and messages are the config
// loader's (platform::applySetting), then the tracker's own relations (platform::checkConfig).
#include <string>
#include <vector>

#include "footfollow/track/tracker_config.hpp"

namespace ff::tool {

// Applies "key=value" to cfg; false with err naming the problem (unknown key, type, range).
[[nodiscard]] bool applyTrackerSetting(const std::string& kv, track::TrackerConfig& cfg, std::string& err);
// The keys accepted, comma-separated (for --help).
[[nodiscard]] const char* trackerSettingNames();

}  // namespace ff::tool
