// Tests for engine/src/step/surfaces.cpp.
#include "step/surfaces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sample/packing.h"
#include "scenes/scenes.h"
#include "step/hydraulics.h"

namespace mudcrack {
namespace {

class SurfacesTest : public ::testing::Test {
 protected:
  // A lattice block 8 × 4 across and 4 high, spacing 1 mm (scenes/column.cpp's lattice).
  void SetUp() override {
    CaseSpec c = ColumnPreset();
    c.geometry.r_min_mm = c.geometry.r_max_mm = 0.5;
    c.geometry.width_mm = 4.0;
    c.geometry.height_mm = 4.0;
    c.evaporation.rate_mm_per_h = {{0.0, 10.0}, {0.2, 0.1}};
    c.evaporation.crack_open_gap = 0.05;  // mean radii
    ASSERT_TRUE(BuildColumnScene(c, &m_, &s_).ok());
  }
  // Breaks the bonds between particles on either side of x = plane and moves the side x > plane by dx.
  void Crack(double plane, double dx, bool boundary_too) {
    for (int32_t b = 0; b < m_.n_bonds0(); ++b) {
      const bool soil_pair = m_.bond_j[b] < m_.n_soil;
      if (!soil_pair && !boundary_too) continue;
      if ((s_.particles.x[m_.bond_i[b]].x() < plane) != (s_.particles.x[m_.bond_j[b]].x() < plane)) s_.bonds.broken[b] = 1;
    }
    for (int32_t i = 0; i < m_.n_particles; ++i)
      if (s_.particles.x[i].x() > plane) s_.particles.x[i].x() += dx;
  }
  bool Top(int32_t i) const { return s_.particles.x[i].z() > 3e-3; }
  Model m_;
  State s_;
};

TEST_F(SurfacesTest, FlatLayerExposesOnlyItsTopLayer) {
  FindSurfaces(m_, s_);
  int tops = 0;
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    EXPECT_EQ(s_.hydraulics.surface[i], Top(i) ? 1 : 0) << i;
    tops += s_.hydraulics.surface[i] == 1;
  }
  EXPECT_EQ(tops, 16);
}

TEST_F(SurfacesTest, PlanarCrackExposesItsTwoFaces) {
  Crack(2e-3, 0.2e-3, false);
  FindSurfaces(m_, s_);
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    const double x = s_.particles.x[i].x();
    const bool face = std::abs(x - 1.5e-3) < 1e-9 || std::abs(x - 2.7e-3) < 1e-9;
    EXPECT_EQ(s_.hydraulics.surface[i], Top(i) ? 1 : (face ? 2 : 0)) << i;
  }
}

TEST_F(SurfacesTest, ABrokenBondThatHasNotOpenedExposesNothing) {
  Crack(2e-3, 0.01e-3, false);  // 0.01 mm < 0.05 mean radii = 0.025 mm
  FindSurfaces(m_, s_);
  for (int32_t i = 0; i < m_.n_soil; ++i) EXPECT_EQ(s_.hydraulics.surface[i], Top(i) ? 1 : 0) << i;
}

TEST_F(SurfacesTest, DetachmentFromTheMouldCountsAsCrackSurface) {
  // the soil pulls away from the −x wall: the wall's soil–boundary bonds break and open
  for (int32_t b = 0; b < m_.n_bonds0(); ++b)
    if (m_.bond_j[b] >= m_.n_soil && s_.particles.x[m_.bond_j[b]].x() < 0.0) s_.bonds.broken[b] = 1;
  for (int32_t i = 0; i < m_.n_soil; ++i) s_.particles.x[i].x() += 0.2e-3;
  FindSurfaces(m_, s_);
  int side = 0;
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    const bool wall = s_.particles.x[i].x() < 1e-3;
    EXPECT_EQ(s_.hydraulics.surface[i], Top(i) ? 1 : (wall ? 2 : 0)) << i;
    side += s_.hydraulics.surface[i] == 2;
  }
  EXPECT_EQ(side, 4 * 3);
}

TEST_F(SurfacesTest, EvaporationDemandTotalsTheRateTimesTheInitialAreaWhateverTheCracks) {
  Crack(2e-3, 0.2e-3, true);
  FindSurfaces(m_, s_);
  const double t0 = 3600.0, dt = 1800.0;
  ComputeEvaporationDemand(m_, s_, t0, dt);
  const double mean_rate = m_.evaporation.rate.Integral(t0, t0 + dt) / dt;
  double total = 0.0, top = 0.0, crack = 0.0;
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    total += s_.hydraulics.demand[i];
    const double per_area = s_.hydraulics.demand[i] / EvaporativeArea(m_, s_, i);
    if (s_.hydraulics.surface[i] == 1) top = per_area;
    if (s_.hydraulics.surface[i] == 2) crack = per_area;
    if (s_.hydraulics.surface[i] == 0) {
      EXPECT_EQ(s_.hydraulics.demand[i], 0.0);
    }
  }
  EXPECT_NEAR(total / (mean_rate * m_.evaporation.top_area0), 1.0, 1e-14);
  EXPECT_NEAR(crack / top, 0.1, 1e-14);  // E_cs = 0.1 E_ss (Eq. 43b)
}

TEST_F(SurfacesTest, RandomPackingTopSurfaceIsAboutOneLayer) {
  PackingSpec spec;
  spec.length = spec.width = 12e-3;
  spec.height = 5e-3;
  spec.r_min = 0.45e-3;
  spec.r_max = 0.7e-3;
  Packing p;
  ASSERT_TRUE(GeneratePacking(spec, &p).ok());
  Model m = m_;
  State s = s_;
  m.n_soil = p.n_soil;
  m.n_particles = p.size();
  m.bond_i.clear(), m.bond_j.clear(), m.bond_type.clear();
  m.volume0.assign(p.n_soil, 1e-9);
  m.solid_volume.assign(p.n_soil, 1e-10);
  s.particles.x = p.position;
  s.particles.radius = p.radius;
  s.bonds = BondState();
  InitHydraulics(m, s);
  FindSurfaces(m, s);
  double area = 0.0, lowest = 1.0;
  for (int32_t i = 0; i < m.n_soil; ++i)
    if (s.hydraulics.surface[i] == 1) {
      area += std::numbers::pi * p.radius[i] * p.radius[i];
      lowest = std::min(lowest, p.position[i].z());
    }
  // the exposed caps cover most of the plan area, and no exposed centre lies deep in the layer
  EXPECT_GT(area, 0.5 * spec.length * spec.width);
  EXPECT_LT(area, 1.2 * spec.length * spec.width);
  EXPECT_GT(lowest, spec.height - 4.0 * spec.r_max);
  std::printf("random packing: %d soil, exposed caps %.2f of the plan area, lowest exposed centre %.2f mm\n", m.n_soil,
              area / (spec.length * spec.width), lowest * 1e3);
}

}  // namespace
}  // namespace mudcrack
