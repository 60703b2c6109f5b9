#include "footfollow/platform/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "footfollow/hal/sim/world/illumination.hpp"

namespace ff::platform::sim {
namespace {

TEST(Scenario, LightProfileNamesRoundTrip) {
  for (LightProfile p : {LightProfile::kPaper, LightProfile::kRamp, LightProfile::kConstant, LightProfile::kStep,
                         LightProfile::kFlicker, LightProfile::kDeep}) {
    LightProfile q = LightProfile::kConstant;
    ASSERT_TRUE(parseLightProfile(lightProfileName(p), q)) << lightProfileName(p);
    EXPECT_EQ(q, p);
  }
  LightProfile q = LightProfile::kPaper;
  EXPECT_FALSE(parseLightProfile("dark", q));
  EXPECT_EQ(q, LightProfile::kPaper);  // unchanged on an unknown name
}

TEST(Scenario, DeepProfileIsFig7GoingOnDown) {
  ScenarioConfig c;
  c.light = LightProfile::kPaper;
  const world::WorldConfig paper = scenarioWorld(c);
  c.light = LightProfile::kDeep;
  const world::WorldConfig deep = scenarioWorld(c);
  EXPECT_EQ(deep.light.profile, paper.light.profile);
  EXPECT_DOUBLE_EQ(deep.light.litLux, paper.light.litLux);
  EXPECT_DOUBLE_EQ(paper.light.darkLux, 1.8);
  EXPECT_DOUBLE_EQ(deep.light.darkLux, 0.2);
}

}  // namespace
}  // namespace ff::platform::sim
