#include "footfollow/platform/sim/scenario.hpp"

#include <cstring>

#include "footfollow/core/rng.hpp"

namespace ff::platform::sim {

bool parseLightProfile(const char* n, LightProfile& out) noexcept {
  if (n == nullptr) return false;
  if (!std::strcmp(n, "paper")) out = LightProfile::kPaper;
  else if (!std::strcmp(n, "ramp")) out = LightProfile::kRamp;
  else if (!std::strcmp(n, "deep")) out = LightProfile::kDeep;
  else if (!std::strcmp(n, "constant")) out = LightProfile::kConstant;
  else if (!std::strcmp(n, "step")) out = LightProfile::kStep;
  else if (!std::strcmp(n, "flicker")) out = LightProfile::kFlicker;
  else return false;
  return true;
}

const char* lightProfileName(LightProfile p) noexcept {
  switch (p) {
    case LightProfile::kPaper: return "paper";
    case LightProfile::kRamp: return "ramp";
    case LightProfile::kDeep: return "deep";
    case LightProfile::kConstant: return "constant";
    case LightProfile::kStep: return "step";
    case LightProfile::kFlicker: return "flicker";
  }
  return "?";
}

world::WorldConfig scenarioWorld(const ScenarioConfig& c) noexcept {
  using namespace world;
  WorldConfig w = defaultWorldConfig();
  Pcg32 rng(c.seed, 0x5CE7A210ULL);
  const auto u = [&](double a, double b) { return c.vary ? a + (b - a) * rng.uniform01() : 0.5 * (a + b); };
  WalkPathConfig& p = w.persons[0].path;
  // The person stands far down the corridor (its feet above the rows the firmware searches for a
  // newcomer) while the robot learns the background, walks up to the robot and stands in front of
  // it (the robot acquires), turns round, and walks the paper's corridor: two gentle turns, one
  // stop, on into the dark. The stop in front lands at x ~ 1.25 m (arc length 3.6 m = 6 steps).
  const double y0 = u(0.15, 0.3);
  const Vec2 pts[] = {{4.85, y0},        {1.0, y0},          {1.0, y0 - 0.5},  {7.0, u(-0.25, 0.25)},
                      {10.0, 0.6 + u(-0.25, 0.25)}, {15.0, 0.6 + u(-0.25, 0.25)}, {18.0, -0.2 + u(-0.25, 0.25)},
                      {30.0, -0.2 + u(-0.2, 0.2)}};
  p.waypointCount = 8;
  for (int i = 0; i < 8; ++i) p.waypoints[i] = pts[i];
  p.turnRadius_m = 1.2;
  p.startDelay_s = c.startDelay_s;
  p.legCount = 3;
  p.legs[0] = WalkLeg{3.6, u(0.6, 0.8), u(2.0, 3.0)};  // up to the robot, stand
  p.legs[1] = WalkLeg{u(11.5, 13.5), u(0.8, 1.2), u(1.0, 3.0)};
  p.legs[2] = WalkLeg{0.0, u(0.8, 1.2), 0.0};
  w.corridor.textureSeed = 12345u;  // the same corridor for every trial
  IlluminationConfig& L = w.light;
  switch (c.light) {
    case LightProfile::kPaper: break;  // Fig. 7: 27.4 lx -> 1.8 lx along the corridor
    case LightProfile::kDeep: L.darkLux = 0.2; break;  // Fig. 7's shape, on down to 0.2 lx (no censoring)
    case LightProfile::kRamp:
      L.profile = LuxProfile::kTimeRamp;
      L.litLux = 27.4; L.darkLux = 1.0; L.t0_s = 6.0; L.t1_s = 30.0;
      break;
    case LightProfile::kConstant:
      L.profile = LuxProfile::kConstant;
      L.litLux = 27.4;
      break;
    case LightProfile::kStep:
      L.profile = LuxProfile::kTimeStep;
      L.litLux = 27.4; L.darkLux = 3.0; L.t0_s = 12.0;
      break;
    case LightProfile::kFlicker:
      L.flickerDepth = 0.3;
      break;
  }
  if (c.shoes == Shoes::kNavy) {
    w.persons[0].look.shoe = Rgb{0.035, 0.045, 0.110};  // navy leather/canvas
    w.persons[0].look.sole = Rgb{0.060, 0.060, 0.070};  // dark rubber
  }
  if (c.distractors) addDistractors(w);
  return w;
}

double scenarioWalkEnd_s(const world::WorldConfig& w) noexcept {
  auto p = world::WalkPath::create(w.persons[0].path);
  return p ? p->endTime_s() : 0.0;
}

}  // namespace ff::platform::sim
