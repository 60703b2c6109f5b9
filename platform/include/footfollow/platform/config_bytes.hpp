#pragma once
// The byte check a config text passes BEFORE toml++ sees it. toml++ 3.3.0 (Debian 12) has
// undefined behaviour on some inputs (an assumption in parse_key(), __builtin_unreachable in
// is_non_ascii_horizontal_whitespace()); this check makes every such input an error:
//  - outside strings and comments only ASCII; inside them only valid UTF-8 (no surrogates,
//    no overlong forms, nothing above U+10FFFF);
//  - no control characters but tab, CR and LF (anywhere);
//  - a table header "[" or "[[" (after spaces or tabs) is followed by a bare key character,
//    a quote or "]";
//  - in a multi-line basic string, the character after a backslash, and the first character
//    after a line-ending backslash's whitespace, are ASCII.
// Thread: init only. Deterministic: yes. Allocates nothing.
#include <cstddef>
#include <optional>
#include <string_view>

namespace ff::platform {

// loadConfig() reads only regular files of at most this size (1 MiB; robot.toml is ~3 KiB).
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;

struct ConfigByteError {
  int line = 0;    // 1-based
  int column = 0;  // 1-based, in characters (UTF-8 sequences count once)
  const char* problem = "";
};

// nullopt when toml_text is safe to hand to toml++ (it may still be bad TOML).
[[nodiscard]] std::optional<ConfigByteError> checkConfigBytes(std::string_view toml_text) noexcept;

}  // namespace ff::platform
