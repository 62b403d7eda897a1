// Tests for engine/src/scenes/scene_registry.cpp and engine/src/scenes/presets.cpp.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

class SceneRegistryTest : public ::testing::Test {};

TEST_F(SceneRegistryTest, EverySceneIsFoundByItsNameAndNamesItsDriver) {
  for (const SceneInfo& s : Scenes()) EXPECT_EQ(FindScene(s.name), &s) << s.name;
  EXPECT_EQ(FindScene("pendulum"), nullptr);
  EXPECT_EQ(FindScene("drying")->driver, DriverKind::kDrying);
  EXPECT_EQ(FindScene("column")->driver, DriverKind::kDrying) << "hydraulics only, on physical time";
  EXPECT_EQ(FindScene("three-point-bending")->driver, DriverKind::kLoading);
  EXPECT_EQ(FindScene("bonded-bar-tension")->driver, DriverKind::kLoading);
}

TEST_F(SceneRegistryTest, EveryPresetBuildsACaseOfItsOwnNameForARegisteredScene) {
  std::set<std::string> names;
  for (const PresetInfo& p : Presets()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name << " registered twice";
    CaseSpec c;
    ASSERT_TRUE(GetPreset(p.name, &c).ok()) << p.name;
    EXPECT_EQ(c.preset, p.name);
    EXPECT_NE(FindScene(c.scene), nullptr) << p.name << ": scene " << c.scene;
  }
  EXPECT_EQ(names.size(), 9u);
}

TEST_F(SceneRegistryTest, AnUnknownPresetIsNotFoundAndTheMessageListsTheNames) {
  CaseSpec c;
  const Status st = GetPreset("sr9", &c);
  EXPECT_EQ(st.code(), Status::Code::kNotFound);
  for (const PresetInfo& p : Presets()) EXPECT_NE(st.message().find(p.name), std::string::npos) << p.name;
}

}  // namespace
}  // namespace mudcrack
