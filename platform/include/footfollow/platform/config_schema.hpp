#pragma once
// The config schema as data, for the loader, --set, the key listing and the tests: one KeyInfo
// per key (from visitConfig over a default Config), and the one routine that stores a value
// into a key with the type/range/choice checks and the messages every entry point shares.
// Thread: init only (allocates).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "footfollow/platform/config.hpp"

namespace ff::platform {

enum class KeyType : std::uint8_t { kBool, kInt, kIntSet, kNumber, kString, kChoice };

struct KeyInfo {
  std::string key;        // "mount.tilt_deg"
  KeyType type = KeyType::kString;
  param::Spec spec;       // unit, range, doc, choices (user units)
  std::string def;        // the default as TOML would write it ("20", "\"v4l2\"", "true")
};

// Every key, in documentation order (the defaults: a default-constructed Config).
[[nodiscard]] const std::vector<KeyInfo>& configSchema();
[[nodiscard]] const KeyInfo* findKey(std::string_view key);
[[nodiscard]] bool knownSection(std::string_view section);
[[nodiscard]] const char* keyTypeName(KeyType t);
// Every key's value in c, as KeyInfo::def writes defaults (same order as configSchema()).
[[nodiscard]] std::vector<std::string> configValues(Config& c);
// "integer in [64, 640] px", "one of v4l2|sim", "true or false", "a string".
[[nodiscard]] std::string rangeText(const KeyInfo& k);

// One value as written (a TOML node, or the text after '=' in --set).
struct RawValue {
  enum class Kind : std::uint8_t { kBool, kInt, kFloat, kString, kOther };
  Kind kind = Kind::kOther;
  bool b = false;
  std::int64_t i = 0;
  double d = 0.0;
  std::string s;
  std::string what;  // for type errors: "a string", "an integer", "a table", ...
};
// --set text: true/false, an integer, a number, a "quoted" or bare string.
[[nodiscard]] RawValue rawFromText(std::string_view text);

// Stores v into key (at: message prefix, "robot.toml:12: "). An error names the key and the
// allowed range; c is unchanged then. Unknown keys are errors.
[[nodiscard]] std::optional<ConfigError> assignKey(Config& c, std::string_view key, const RawValue& v, std::string_view at);

}  // namespace ff::platform
