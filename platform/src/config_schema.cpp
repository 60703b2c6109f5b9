// The schema as data (KeyInfo per key) and the one value-storing routine of every entry point.
#include "footfollow/platform/config_schema.hpp"

#include <charconv>
#include <cmath>
#include <type_traits>

namespace ff::platform {
namespace {

template <class T>
constexpr KeyType keyTypeOf(const param::Spec& s) {
  if constexpr (std::is_same_v<T, bool>) return KeyType::kBool;
  else if constexpr (std::is_enum_v<T>) return KeyType::kChoice;
  else if constexpr (std::is_same_v<T, std::string>) return s.choices != nullptr ? KeyType::kChoice : KeyType::kString;
  else if constexpr (std::is_integral_v<T>) return s.choices != nullptr ? KeyType::kIntSet : KeyType::kInt;
  else return KeyType::kNumber;
}

std::string fullKey(const char* section, const param::Spec& s) {
  std::string k = std::string(section) + ".";
  if (s.group != nullptr) k += std::string(s.group) + ".";
  return k + s.name;
}

// Shortest text that reads back as the same value.
std::string shortest(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
std::string shortest(float v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
// A scaled value back in the user's unit (rounded to 12 digits: deg from rad).
std::string userNumber(double field, double scale) {
  if (scale == 1.0) return shortest(field);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", field / scale);
  return buf;
}

// The i-th '|'-separated name, or "" past the end.
std::string_view choiceAt(const char* choices, int i) {
  std::string_view c(choices);
  for (; i > 0; --i) {
    const auto bar = c.find('|');
    if (bar == std::string_view::npos) return {};
    c.remove_prefix(bar + 1);
  }
  return c.substr(0, c.find('|'));
}
int choiceIndex(const char* choices, std::string_view v) {
  for (int i = 0;; ++i) {
    const std::string_view c = choiceAt(choices, i);
    if (c.empty()) return -1;
    if (c == v) return i;
  }
}

template <class T>
std::string defaultText(const T& f, const param::Spec& s) {
  if constexpr (std::is_same_v<T, bool>) return f ? "true" : "false";
  else if constexpr (std::is_enum_v<T>) return "\"" + std::string(choiceAt(s.choices, static_cast<int>(f))) + "\"";
  else if constexpr (std::is_same_v<T, std::string>) return "\"" + f + "\"";
  else if constexpr (std::is_integral_v<T>) {
    if (s.scale == 1.0) return std::to_string(static_cast<std::int64_t>(f));
    return std::to_string(static_cast<std::int64_t>(std::llround(static_cast<double>(f) / s.scale)));
  } else if constexpr (std::is_same_v<T, float>) return shortest(f);
  else return userNumber(f, s.scale);
}

struct SchemaBuilder {
  std::vector<KeyInfo>* out;
  template <class T>
  void operator()(const char* section, T& f, const param::Spec& s) const {
    out->push_back(KeyInfo{fullKey(section, s), keyTypeOf<T>(s), s, defaultText(f, s)});
  }
};

ConfigError keyError(const KeyInfo& k, std::string_view at, const std::string& got) {
  return ConfigError{k.key, std::string(at) + "'" + k.key + "' must be " + rangeText(k) + " (got " + got + ")"};
}

std::string gotText(const RawValue& v) {
  switch (v.kind) {
    case RawValue::Kind::kBool: return v.b ? "true" : "false";
    case RawValue::Kind::kInt: return std::to_string(v.i);
    case RawValue::Kind::kFloat: return shortest(v.d);
    case RawValue::Kind::kString: return "\"" + v.s + "\"";
    case RawValue::Kind::kOther: break;
  }
  return v.what;
}

// Stores v into f after the checks of k; an error leaves f unchanged.
template <class T>
std::optional<ConfigError> store(T& f, const KeyInfo& k, const RawValue& v, std::string_view at) {
  using K = RawValue::Kind;
  const param::Spec& s = k.spec;
  const auto wrongType = [&] { return keyError(k, at, v.what); };
  if constexpr (std::is_same_v<T, bool>) {
    if (v.kind != K::kBool) return wrongType();
    f = v.b;
  } else if constexpr (std::is_enum_v<T> || std::is_same_v<T, std::string>) {
    if (v.kind != K::kString) return wrongType();
    if (s.choices != nullptr) {
      const int i = choiceIndex(s.choices, v.s);
      if (i < 0) return keyError(k, at, gotText(v));
      if constexpr (std::is_enum_v<T>) f = static_cast<T>(i);
      else f = v.s;
    } else if constexpr (std::is_same_v<T, std::string>) {
      f = v.s;
    }
  } else if constexpr (std::is_integral_v<T>) {
    if (v.kind != K::kInt) return wrongType();
    if (s.choices != nullptr) {
      if (choiceIndex(s.choices, std::to_string(v.i)) < 0) return keyError(k, at, gotText(v));
    } else if (static_cast<double>(v.i) < s.min || static_cast<double>(v.i) > s.max) {
      return keyError(k, at, gotText(v));
    }
    f = static_cast<T>(std::llround(static_cast<double>(v.i) * s.scale));
  } else {
    double d = 0.0;
    if (v.kind == K::kFloat) d = v.d;
    else if (v.kind == K::kInt) d = static_cast<double>(v.i);
    else return wrongType();
    if (!std::isfinite(d) || d < s.min || d > s.max) return keyError(k, at, gotText(v));
    f = static_cast<T>(d * s.scale);
  }
  return std::nullopt;
}

struct Assigner {
  const KeyInfo* k;
  const RawValue* v;
  std::string_view at;
  std::optional<ConfigError>* err;
  bool* found;
  template <class T>
  void operator()(const char* section, T& f, const param::Spec& s) const {
    if (*found || fullKey(section, s) != k->key) return;
    *found = true;
    *err = store(f, *k, *v, at);
  }
};

std::string fmtRange(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

}  // namespace

const std::vector<KeyInfo>& configSchema() {
  static const std::vector<KeyInfo> schema = [] {
    std::vector<KeyInfo> out;
    Config c;
    visitConfig(c, SchemaBuilder{&out});
    return out;
  }();
  return schema;
}

std::vector<std::string> configValues(Config& c) {
  std::vector<KeyInfo> keys;
  visitConfig(c, SchemaBuilder{&keys});
  std::vector<std::string> out;
  for (KeyInfo& k : keys) out.push_back(std::move(k.def));
  return out;
}

const KeyInfo* findKey(std::string_view key) {
  for (const KeyInfo& k : configSchema())
    if (k.key == key) return &k;
  return nullptr;
}

bool knownSection(std::string_view section) {
  for (const KeyInfo& k : configSchema())
    if (k.key.size() > section.size() && k.key.starts_with(section) && k.key[section.size()] == '.') return true;
  return false;
}

const char* keyTypeName(KeyType t) {
  switch (t) {
    case KeyType::kBool: return "bool";
    case KeyType::kInt: return "integer";
    case KeyType::kIntSet: return "integer";
    case KeyType::kNumber: return "number";
    case KeyType::kString: return "string";
    case KeyType::kChoice: return "string";
  }
  return "";
}

std::string rangeText(const KeyInfo& k) {
  const std::string unit = *k.spec.unit != '\0' ? std::string(" ") + k.spec.unit : std::string();
  switch (k.type) {
    case KeyType::kInt: return "integer in [" + fmtRange(k.spec.min) + ", " + fmtRange(k.spec.max) + "]" + unit;
    case KeyType::kNumber: return "number in [" + fmtRange(k.spec.min) + ", " + fmtRange(k.spec.max) + "]" + unit;
    case KeyType::kIntSet: return std::string("one of ") + k.spec.choices + unit;
    case KeyType::kChoice: return std::string("one of ") + k.spec.choices;
    case KeyType::kBool: return "true or false";
    case KeyType::kString: return "a string";
  }
  return "";
}

RawValue rawFromText(std::string_view t) {
  RawValue v;
  if (t == "true" || t == "false") {
    v.kind = RawValue::Kind::kBool;
    v.b = t == "true";
    v.what = "a boolean";
    return v;
  }
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') {
    v.kind = RawValue::Kind::kString;
    v.s = std::string(t.substr(1, t.size() - 2));
    v.what = "a string";
    return v;
  }
  const char* b = t.data();
  const char* e = b + t.size();
  if (!t.empty() && *b == '+') ++b;
  std::int64_t i = 0;
  if (auto r = std::from_chars(b, e, i); r.ec == std::errc() && r.ptr == e && b != e) {
    v.kind = RawValue::Kind::kInt;
    v.i = i;
    v.what = "an integer";
    return v;
  }
  double d = 0.0;
  if (auto r = std::from_chars(b, e, d); r.ec == std::errc() && r.ptr == e && b != e) {
    v.kind = RawValue::Kind::kFloat;
    v.d = d;
    v.what = "a floating-point number";
    return v;
  }
  v.kind = RawValue::Kind::kString;  // a bare word: a string
  v.s = std::string(t);
  v.what = "a string";
  return v;
}

std::optional<ConfigError> assignKey(Config& c, std::string_view key, const RawValue& v, std::string_view at) {
  const KeyInfo* k = findKey(key);
  if (k == nullptr) return ConfigError{std::string(key), std::string(at) + "unknown key '" + std::string(key) + "'"};
  std::optional<ConfigError> err;
  bool found = false;
  visitConfig(c, Assigner{k, &v, at, &err, &found});
  return err;
}

}  // namespace ff::platform
