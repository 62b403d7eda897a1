// Tests for engine/src/state.cpp.
#include <gtest/gtest.h>

#include "mudcrack/model.h"
#include "mudcrack/state.h"
#include "step/lattice.h"

namespace mudcrack {
namespace {

using testing_lattice::BuildLattice;

class StateTest : public ::testing::Test {
 protected:
  void SetUp() override { BuildLattice(4, 3, 3, 0.5e-3, true, 3, &m_); }
  Model m_;
};

TEST_F(StateTest, MakeStateSizesEveryParticleAndBondArrayFromTheModel) {
  const State s = MakeState(m_);
  const size_t n = m_.n_particles, nb = m_.n_bonds0();
  ASSERT_GT(nb, 0u);
  const ParticleState& p = s.particles;
  EXPECT_EQ(p.x, m_.position0);
  EXPECT_EQ(p.radius, m_.radius0);
  for (size_t len : {p.v.size(), p.omega.size(), p.force.size(), p.torque.size(), p.mass.size(), p.inertia.size(),
                     p.stiffness.size()})
    EXPECT_EQ(len, n);
  const BondState& b = s.bonds;
  for (size_t len : {b.broken.size(), b.gap0.size(), b.un_plastic.size(), b.us.size(), b.us_plastic.size(),
                     b.plastic_n.size(), b.plastic_s.size(), b.damage.size(), b.mode_angle.size(),
                     b.normal_stress.size(), b.force.size(), b.normal.size(), b.kn.size(), b.strength.size(),
                     b.softening.size(), b.area.size()})
    EXPECT_EQ(len, nb);
  EXPECT_EQ(p.v[n - 1], Vec3::Zero());
  EXPECT_EQ(b.damage[nb - 1], 0.0);
  EXPECT_EQ(b.broken[0], 0);
  // no water model yet: the hydraulic arrays are InitHydraulics' to size
  EXPECT_TRUE(s.hydraulics.water.empty());
  EXPECT_TRUE(s.shrink.water_at_update.empty());
}

TEST_F(StateTest, ResizeStateFillsOnlyTheArraysOfAnotherLength) {
  State s = MakeState(m_);
  s.bonds.damage[2] = 0.5;
  s.particles.v[1] = Vec3(1, 2, 3);
  s.bonds.mode_angle.clear();  // as read from a checkpoint written before the field existed
  s.particles.stiffness.resize(3, 7.0);
  ResizeState(m_, s);
  EXPECT_EQ(s.bonds.mode_angle, std::vector<double>(m_.n_bonds0(), 0.0));
  EXPECT_EQ(s.particles.stiffness, std::vector<double>(m_.n_particles, 0.0));
  EXPECT_EQ(s.bonds.damage[2], 0.5);
  EXPECT_EQ(s.particles.v[1], Vec3(1, 2, 3));
}

}  // namespace
}  // namespace mudcrack
