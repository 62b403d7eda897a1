// Tests for engine/src/scenes/column.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "../step/hydraulic_column.h"
#include "scenes/scenes.h"
#include "water_only_run.h"
#include "step/hydraulics.h"
#include "step/shrinkage.h"
#include "step/surfaces.h"

namespace mudcrack {
namespace {

class ColumnTest : public ::testing::Test {
 protected:
  // Runs the column preset at `resolution` to each of `times` [s] with the hydraulic stages, and
  // returns the L2 error of θ(z) at the particles relative to the L2 norm of θ0 − θ_exact(z).
  std::vector<double> RelativeL2Errors(double resolution, const std::vector<double>& times, bool one_wide = false) {
    CaseSpec c = ColumnPreset();
    c.resolution = resolution;
    if (one_wide) c.geometry.width_mm = 0.1;  // one particle across: the same 1D problem, cheaper
    Model m;
    State s;
    EXPECT_TRUE(BuildColumnScene(c, &m, &s).ok());
    const double q = 0.18e-3 / 3600.0, d = 36e-6 / 3600.0, l = c.geometry.height_mm * 1e-3;
    const double theta0 = s.hydraulics.water[0] / ContinuumVolume(m, s, 0);
    std::vector<double> errors;
    double t = 0.0;
    for (double target : times) {
      RunWaterOnlyUntil(m, s, &t, target);
      double err = 0.0, norm = 0.0;
      for (int32_t i = 0; i < m.n_soil; ++i) {
        const double exact = ColumnSeriesSolution(s.particles.x[i].z(), t, theta0, q, d, l);
        const double theta = s.hydraulics.water[i] / ContinuumVolume(m, s, i);
        err += (theta - exact) * (theta - exact);
        norm += (theta0 - exact) * (theta0 - exact);
      }
      errors.push_back(std::sqrt(err / norm));
    }
    n_soil_ = m.n_soil;
    return errors;
  }
  int32_t n_soil_ = 0;
};

TEST_F(ColumnTest, LatticeHasSixContactsPerParticleExceptTheOpenTop) {
  Model m;
  State s;
  ASSERT_TRUE(BuildColumnScene(ColumnPreset(), &m, &s).ok());
  EXPECT_EQ(m.n_soil, 2 * 2 * 11);  // h = 12.4/11 mm, 2.3 mm across
  std::vector<int> contacts(m.n_soil, 0);
  for (int32_t b = 0; b < m.n_bonds0(); ++b) {
    ++contacts[m.bond_i[b]];
    if (m.bond_j[b] < m.n_soil) ++contacts[m.bond_j[b]];
  }
  double top_area = 0.0;
  for (int32_t i = 0; i < m.n_soil; ++i) {
    const bool top = s.particles.x[i].z() > 12.4e-3 - 12.4e-3 / 11.0;
    EXPECT_EQ(contacts[i], top ? 5 : 6) << i;
    EXPECT_EQ(s.hydraulics.surface[i], top ? 1 : 0) << i;
    if (top) top_area += 1.0;
  }
  EXPECT_EQ(top_area, 4.0);
  EXPECT_NEAR(m.evaporation.top_area0, std::pow(2 * 12.4e-3 / 11.0, 2), 1e-15);
}

TEST_F(ColumnTest, MatchesTheSeriesSolutionWithin2PercentAtTheDefaultResolution) {
  // L²/D = 4.3 h: 1 h is early (a boundary layer at the top), 6 h is past the transient.
  const std::vector<double> errors = RelativeL2Errors(1.0, {3600.0, 6.0 * 3600.0});
  std::printf("preset column, resolution 1: relative L2 error %.4f at 1 h, %.4f at 6 h\n", errors[0], errors[1]);
  for (double e : errors) EXPECT_LE(e, 0.02);
}

TEST_F(ColumnTest, ErrorDecreasesWithResolution) {
  const std::vector<double> times = {3600.0, 6.0 * 3600.0};
  std::vector<std::vector<double>> errors;
  for (double res : {1.0, 2.0, 4.0, 8.0}) {
    errors.push_back(RelativeL2Errors(res, times, true));
    std::printf("resolution %.0f (%d particles high): relative L2 error %.5f at 1 h, %.5f at 6 h\n", res, n_soil_,
                errors.back()[0], errors.back()[1]);
  }
  for (size_t k = 1; k < errors.size(); ++k)
    for (size_t t = 0; t < times.size(); ++t) EXPECT_LT(errors[k][t], 0.75 * errors[k - 1][t]) << k << " " << t;
}

}  // namespace
}  // namespace mudcrack
