#pragma once
// Parameter declarations: each module lists its parameters ONCE, next to its config struct, as a
// constexpr visitor
//   template <class V> constexpr void visitParams(SomeConfig& c, V&& v) {
//     v(c.v_max_mps, param::Spec{"v_max_mps", "m/s", 0.05, 1.5, "|v| limit"}); ... }
// The default of a parameter IS the struct's member initialiser (visit a default-constructed
// struct to read it), so there is one default per parameter. The platform's config loader, its
// key listing, the tool's --set and docs/config.md are all visitors (platform/src/config*.cpp).
// Field types a visitor must handle: bool, integral types, float, double, enums (with choices:
// the i-th name is static_cast<E>(i)), and, in platform sections only, owned strings.
// Pure: no allocation, no OS, no strings beyond const char*. Thread: any. Deterministic: n/a.

namespace ff::param {

struct Spec {
  const char* name = "";       // key leaf as users write it ("tilt_deg")
  const char* unit = "";       // the user's unit ("deg", "m/s"; "" = none)
  double min = 0.0;            // inclusive range, in the user's unit (numbers only)
  double max = 0.0;
  const char* doc = "";        // one line
  double scale = 1.0;          // field value = user value * scale (deg -> rad, ms -> ns)
  const char* choices = nullptr;  // '|'-separated names (enums, strings) or values (integer sets)
  const char* group = nullptr;    // sub-table inside the section ("noise" -> tracker.noise.*)
};

// The exact degree -> radian factor (as camera::degToRad).
inline constexpr double kRadPerDeg = 3.14159265358979323846264338327950288 / 180.0;
inline constexpr double kNsPerMs = 1'000'000.0;

// Forwards every declaration of a nested struct with its group set (one nesting level).
template <class V>
struct InGroup {
  V& v;
  const char* group;
  template <class T>
  constexpr void operator()(T& field, Spec s) const {
    s.group = group;
    v(field, s);
  }
};
template <class V>
InGroup(V&, const char*) -> InGroup<V>;

}  // namespace ff::param
