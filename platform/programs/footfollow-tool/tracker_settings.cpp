#include "tracker_settings.hpp"

#include "footfollow/platform/config.hpp"

namespace ff::tool {

bool applyTrackerSetting(const std::string& kv, track::TrackerConfig& cfg, std::string& err) {
  const std::string full = kv.starts_with("tracker.") ? kv : "tracker." + kv;
  if (kv.find('=') == std::string::npos || kv.starts_with("=")) {
    err = "--set wants KEY=VALUE, got '" + kv + "'";
    return false;
  }
  platform::Config c;
  c.firmware.tracker = cfg;
  if (auto r = platform::applySetting(c, full); !r) {
    err = r.error().message;
    if (r.error().message.find("unknown key") != std::string::npos)
      err += " (tracker keys: " + std::string(trackerSettingNames()) + ")";
    return false;
  }
  if (auto r = platform::checkConfig(c); !r) {
    err = "--set " + kv + ": " + r.error().message;
    return false;
  }
  cfg = c.firmware.tracker;
  return true;
}

const char* trackerSettingNames() {
  static const std::string names = [] {
    std::string s;
    for (const std::string& k : platform::configKeys())
      if (k.starts_with("tracker.")) s += (s.empty() ? "" : ", ") + k;
    return s;
  }();
  return names.c_str();
}

}  // namespace ff::tool
