// Shared by drying_test.cpp and drying_slow_test.cpp: runs the free-shrink preset scaled down to
// Ø12 × 4 mm and measures its volumetric strain from the particles' second moments.
#ifndef MUDCRACK_TESTS_ENGINE_SCENES_FREE_SHRINK_RUN_H_
#define MUDCRACK_TESTS_ENGINE_SCENES_FREE_SHRINK_RUN_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "driver/run_context.h"
#include "mudcrack/scene.h"
#include "scenes/scenes.h"
#include "step/crack_analysis.h"

namespace mudcrack {

struct FreeShrinkResult {
  int32_t n_soil = 0;
  double dw = 0.0;           // mean water lost [-]
  double expected = 0.0;     // α_sh Δw [-]
  double bulk = 0.0;         // εv of the soil above its first layer [-]
  double whole = 0.0;        // εv of all the soil [-]
  int64_t broken_ss = 0, broken_sb = 0, ss_bonds = 0, blocks = 0, relaxations = 0, dem_steps = 0;
};

// Dries slowly (0.05 mm/h: w uniform within ~2 %) from 155.3 % to end_w_pct with a mechanical update
// every `threshold` of radius change. The strain comes from the principal second moments about the
// centroid (a rigid shift drops out): εv = 1 − λx λy λz with λ = √(var / var0), positions at t = 0 taken
// after the settling. "bulk" leaves out the first layer, which rests on the mould's base particles:
// they are rough even without friction, and pulled inwards that layer rides up over them and
// contracts a little less than the rest.
inline FreeShrinkResult RunFreeShrink(double end_w_pct, double threshold) {
  struct FirstPositions : Observer {
    void OnSample(const Model& m, const State& s, const Sample&) override {
      if (x.empty()) x.assign(s.particles.x.begin(), s.particles.x.begin() + m.n_soil);
    }
    std::vector<Vec3> x;
  };
  CaseSpec c;
  EXPECT_TRUE(GetPreset("free-shrink", &c).ok());
  c.geometry.diameter_mm = c.geometry.length_mm = c.geometry.width_mm = 12.0;
  c.geometry.height_mm = 4.0;
  c.threads = 1;
  c.evaporation.rate_mm_per_h = {{0.0}, {0.05}};
  c.coupling.radius_threshold = threshold;
  c.motion.relax_tolerance = 1e-3;
  c.stop.end_w_pct = end_w_pct;
  Model m;
  State s;
  FreeShrinkResult r;
  EXPECT_TRUE(BuildDryingScene(c, &m, &s).ok());
  FirstPositions first;
  RunContext ctx;
  ctx.observers = {&first};
  EXPECT_TRUE(RunDrying(m, s, ctx).ok());
  EXPECT_EQ(first.x.size(), static_cast<size_t>(m.n_soil));
  if (first.x.size() != static_cast<size_t>(m.n_soil)) return r;
  auto strain = [&](double z_from) {
    Vec3 c0 = Vec3::Zero(), c1 = Vec3::Zero();
    int k = 0;
    for (int32_t i = 0; i < m.n_soil; ++i)
      if (first.x[i].z() >= z_from) c0 += first.x[i], c1 += s.particles.x[i], ++k;
    c0 /= k, c1 /= k;
    Vec3 v0 = Vec3::Zero(), v1 = Vec3::Zero();
    for (int32_t i = 0; i < m.n_soil; ++i)
      if (first.x[i].z() >= z_from) {
        v0 += (first.x[i] - c0).cwiseAbs2();
        v1 += (s.particles.x[i] - c1).cwiseAbs2();
      }
    return 1.0 - std::sqrt(v1.x() / v0.x() * v1.y() / v0.y() * v1.z() / v0.z());
  };
  const double r_max = c.geometry.r_max_mm * 1e-3 / c.resolution;
  r.n_soil = m.n_soil;
  r.bulk = strain(1.5 * r_max);
  r.whole = strain(-1.0);
  r.dw = m.soil.w0 - MeanWaterContent(m, s);
  r.expected = m.soil.shrinkage_coefficient * r.dw;
  r.broken_ss = s.counters.broken_soil_soil;
  r.broken_sb = s.counters.broken_soil_boundary;
  r.ss_bonds = std::count(m.bond_type.begin(), m.bond_type.end(), BondType::kSoilSoil);
  CrackAnalyzer analyzer;
  r.blocks = analyzer.CountBlocks(m, s);
  r.relaxations = s.counters.relaxations;
  r.dem_steps = s.counters.mechanical_steps;
  return r;
}

inline void PrintFreeShrink(const FreeShrinkResult& r) {
  std::printf("free shrink: %d soil, Δw = %.1f %%: εv expected %.4f, measured %.4f above the first layer (%+.2f %%), "
              "%.4f overall (%+.2f %%); %lld of %lld soil–soil bonds broke; %lld relaxations, %lld DEM steps\n",
              r.n_soil, 100 * r.dw, r.expected, r.bulk, 100 * (r.bulk / r.expected - 1), r.whole,
              100 * (r.whole / r.expected - 1), (long long)r.broken_ss, (long long)r.ss_bonds, (long long)r.relaxations,
              (long long)r.dem_steps);
}

}  // namespace mudcrack

#endif  // MUDCRACK_TESTS_ENGINE_SCENES_FREE_SHRINK_RUN_H_
