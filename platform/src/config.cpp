// The TOML loader (toml++) and --set: both store values through assignKey() (config_schema.cpp)
// and finish with checkConfig() (config_check.cpp).
#include "footfollow/platform/config.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include "footfollow/platform/config_bytes.hpp"
#include "footfollow/platform/config_schema.hpp"

namespace ff::platform {
namespace {

std::string where(std::string_view source, const toml::node& n) {
  return std::string(source) + ":" + std::to_string(n.source().begin.line) + ": ";
}

RawValue rawFromToml(const toml::node& n) {
  RawValue v;
  if (auto b = n.value_exact<bool>()) {
    v.kind = RawValue::Kind::kBool;
    v.b = *b;
  } else if (auto i = n.value_exact<std::int64_t>()) {
    v.kind = RawValue::Kind::kInt;
    v.i = *i;
  } else if (n.is_floating_point()) {
    v.kind = RawValue::Kind::kFloat;
    v.d = n.as_floating_point()->get();
  } else if (auto s = n.value_exact<std::string>()) {
    v.kind = RawValue::Kind::kString;
    v.s = *s;
  }
  const std::string_view name = toml::impl::node_type_friendly_names[static_cast<int>(n.type())];
  v.what = std::string(std::string_view("aeiou").find(name.front()) != std::string_view::npos ? "an " : "a ") + std::string(name);
  return v;
}

std::optional<ConfigError> applyTable(Config& c, const toml::table& t, const std::string& prefix, std::string_view source) {
  for (const auto& [k, n] : t) {
    const std::string key = prefix + "." + std::string(k.str());
    if (const toml::table* sub = n.as_table()) {
      if (auto e = applyTable(c, *sub, key, source)) return e;
      continue;
    }
    if (auto e = assignKey(c, key, rawFromToml(n), where(source, n))) return e;
  }
  return std::nullopt;
}

// Applies one file's keys on top of c.
std::optional<ConfigError> applyToml(Config& c, std::string_view text, std::string_view source) {
  if (const auto bad = checkConfigBytes(text))
    return ConfigError{"", std::string(source) + ":" + std::to_string(bad->line) + ":" + std::to_string(bad->column) + ": " +
                               bad->problem};
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    return ConfigError{"", std::string(source) + ":" + std::to_string(e.source().begin.line) +
                               ": TOML syntax error: " + std::string(e.description())};
  }
  for (const auto& [sec_key, sec_node] : root) {
    const std::string sec(sec_key.str());
    const toml::table* t = sec_node.as_table();
    if (t == nullptr)
      return ConfigError{sec, where(source, sec_node) + "unknown key '" + sec +
                                  "' (top-level keys are sections: camera, mount, control, limits, follow, tracker, "
                                  "supervisor, motor, can, light, rt, watchdog, log, sim)"};
    if (!knownSection(sec)) return ConfigError{sec, where(source, sec_node) + "unknown section [" + sec + "]"};
    if (auto e = applyTable(c, *t, sec, source)) return e;
  }
  return std::nullopt;
}

// The file's text, or why it cannot be a config file. Only a regular file of at most
// kMaxConfigFileBytes: stat() first, so a FIFO is never opened (no blocking), a device
// (/dev/zero) never read; the read itself stops past the cap (a file that grows, /proc).
std::expected<std::string, std::string> readFile(const std::string& path) {
  const auto sys = [&](const char* what) { return std::unexpected(path + ": " + what + ": " + std::strerror(errno)); };
  const auto tooLarge = [&] { return std::unexpected(path + ": larger than 1 MiB (not a config file)"); };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return sys("cannot open config file");
  if (!S_ISREG(st.st_mode)) return std::unexpected(path + ": not a regular file");
  if (st.st_size > static_cast<off_t>(kMaxConfigFileBytes)) return tooLarge();
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return sys("cannot open config file");
  std::string text;
  std::string why;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {  // replaced between stat() and open()
    why = path + ": not a regular file";
  } else {
    text.resize(kMaxConfigFileBytes + 1);
    std::size_t n = 0;
    while (n < text.size()) {
      const ssize_t r = ::read(fd, text.data() + n, text.size() - n);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) {
        why = path + ": cannot read config file: " + std::strerror(errno);
        break;
      }
      if (r == 0) break;
      n += static_cast<std::size_t>(r);
    }
    text.resize(n);
    if (why.empty() && n > kMaxConfigFileBytes) why = tooLarge().error();
  }
  ::close(fd);
  if (!why.empty()) return std::unexpected(why);
  return text;
}

ConfigResult checked(Config c) {
  if (auto ok = checkConfig(c); !ok) return std::unexpected(ok.error());
  return c;
}

}  // namespace

ConfigResult parseConfig(std::string_view toml_text, std::string_view source) {
  Config c;
  if (auto e = applyToml(c, toml_text, source)) return std::unexpected(*e);
  auto r = checked(std::move(c));
  if (!r) r.error().message = std::string(source) + ": " + r.error().message;
  return r;
}

ConfigResult loadConfig(const std::string& path) { return loadConfigLayers({path}); }

ConfigResult loadConfigLayers(const std::vector<std::string>& paths) {
  Config c;
  std::string names;
  for (const std::string& p : paths) {
    const auto text = readFile(p);
    if (!text) return std::unexpected(ConfigError{"", text.error()});
    if (auto e = applyToml(c, *text, p)) return std::unexpected(*e);
    names += (names.empty() ? "" : " + ") + p;
  }
  auto r = checked(std::move(c));
  if (!r) r.error().message = names + ": " + r.error().message;
  return r;
}

std::expected<void, ConfigError> applySetting(Config& c, std::string_view kv) {
  const auto eq = kv.find('=');
  if (eq == std::string_view::npos || eq == 0)
    return std::unexpected(ConfigError{"", "--set wants KEY=VALUE, got '" + std::string(kv) + "'"});
  const std::string_view key = kv.substr(0, eq);
  if (auto e = assignKey(c, key, rawFromText(kv.substr(eq + 1)), "--set: ")) return std::unexpected(*e);
  return {};
}

}  // namespace ff::platform
