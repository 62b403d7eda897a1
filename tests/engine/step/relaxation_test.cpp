// Tests for engine/src/step/relaxation.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "lattice.h"
#include "step/mechanics.h"

namespace mudcrack {
namespace {

using testing_lattice::BuildLattice;
using testing_lattice::SetConstantBondTables;

class RelaxationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    BuildLattice(6, 6, 6, 0.5e-3, true, 3, &m_);
    SetConstantBondTables(&m_, 20e6, 100e3, 10e-6);
    InitMechanics(m_, s_);
  }
  Model m_;
  State s_;
};

TEST_F(RelaxationTest, LatticeUnderGravityRelaxesToTheStaticSettlement) {
  RelaxReport rep;
  ASSERT_TRUE(RelaxToEquilibrium(m_, s_, nullptr, &rep).ok());
  EXPECT_TRUE(rep.converged) << "unbalanced " << rep.unbalanced << " after " << rep.steps;
  EXPECT_GT(rep.steps, 10);
  // the top layer sinks: columns of 5 bonded spheres on a fixed base, linear springs in series
  const double r = 0.5e-3;
  const double mass = 2000.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double kn = 20e6 / (2 * r) * M_PI * r * r;
  // Σ over the 5 bonds of the weight above each / kn; the base bond is a soil–mould bond (E* × 0.25)
  double expected = 5 * mass * 9.81 / (0.25 * kn);
  for (int above = 1; above <= 4; ++above) expected += above * mass * 9.81 / kn;
  int top = 0;
  double sink = 0.0;
  for (int32_t i = 0; i < m_.n_soil; ++i)
    if (m_.position0[i].z() > 4.5 * 2 * r) {
      sink += m_.position0[i].z() - s_.particles.x[i].z();
      ++top;
    }
  sink /= top;
  EXPECT_NEAR(sink, expected, 0.02 * expected);
}

}  // namespace
}  // namespace mudcrack
