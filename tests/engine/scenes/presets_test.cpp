// Tests for engine/src/scenes/presets.cpp: the paper samples' presets carry the paper's snapshots.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mudcrack/scene.h"

namespace mudcrack {
namespace {

CaseSpec Preset(const std::string& name) {
  CaseSpec c;
  EXPECT_TRUE(GetPreset(name, &c).ok()) << name;
  return c;
}

TEST(Presets, RectangularSamplesSnapshotAndMapAtThePapersSr1WaterContents) {
  const std::vector<double> sr1 = {133.9, 124.2, 117.6, 100.7, 96.5, 41.5, 18.9};
  for (const char* name : {"sr1", "sr2"}) {
    const CaseSpec c = Preset(name);
    EXPECT_EQ(c.output.snapshot_w_pct, sr1) << name;
    EXPECT_EQ(c.output.crack_map_w_pct, sr1) << name;
  }
}

TEST(Presets, CircularSamplesSnapshotAndMapAtThePapersSc1WaterContents) {
  const std::vector<double> sc1 = {128.2, 126.8, 115.3, 71.6, 47.0, 15.1};
  for (const char* name : {"sc1", "sc2"}) {
    const CaseSpec c = Preset(name);
    EXPECT_EQ(c.output.snapshot_w_pct, sc1) << name;
    EXPECT_EQ(c.output.crack_map_w_pct, sc1) << name;
  }
}

TEST(Presets, TheSecondSamplesHaveTheirOwnInitialWaterContentAndTheirTwinsEvaporation) {
  EXPECT_EQ(Preset("sr2").soil.w0_pct, 160.7);
  EXPECT_EQ(Preset("sc2").soil.w0_pct, 158.3);
  EXPECT_EQ(Preset("sr2").evaporation.rate_mm_per_h.y, Preset("sr1").evaporation.rate_mm_per_h.y);
  EXPECT_EQ(Preset("sc2").evaporation.rate_mm_per_h.y, Preset("sc1").evaporation.rate_mm_per_h.y);
  // and their descriptions say what is assumed
  for (const PresetInfo& p : Presets()) {
    if (std::string(p.name) != "sr2" && std::string(p.name) != "sc2") continue;
    EXPECT_NE(std::string(p.description).find("assumed"), std::string::npos) << p.name;
  }
}

}  // namespace
}  // namespace mudcrack
