// Tests for engine/src/step/bond_forces.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact/cohesive_frictional.h"
#include "lattice.h"
#include "mudcrack/contact_law.h"
#include "step/bond_forces.h"
#include "step/mechanics.h"

namespace mudcrack {
namespace {

using testing_lattice::BuildLattice;
using testing_lattice::SetConstantBondTables;

// The paper's law without its batched kernel: the bond stage then takes ContactLaw::ComputeBonds'
// default, the law's own Compute for every bond, neither the inlined elastic trial nor the 4-bond lanes.
class SameLawOneByOne final : public ContactLaw {
 public:
  const char* name() const override { return "cohesive-frictional (one by one)"; }
  bool bonded() const override { return true; }
  ContactForce Compute(const ContactInput& in, ContactHistory& h) const override {
    return CohesiveFrictionalLaw::Instance()->Compute(in, h);
  }
};

// A 7 × 5 × 4 lattice (its bond count is not a multiple of 4) with random velocities, spins and
// displacements, some bonds carrying plastic shear and damage, some stretched past their strength, one
// with coincident centres and some broken.
class BondForcesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    BuildLattice(7, 5, 4, 0.5e-3, true, 3, &m_);
    SetConstantBondTables(&m_, 20e6, 100e3, 10e-6);
    InitMechanics(m_, s_);
    ASSERT_NE(m_.n_bonds0() % 4, 0);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    ParticleState& p = s_.particles;
    for (int32_t i = 0; i < m_.n_soil; ++i) {
      p.x[i] += 2e-6 * Vec3(u(rng), u(rng), u(rng));
      p.v[i] = 1e-3 * Vec3(u(rng), u(rng), u(rng));
      p.omega[i] = 2.0 * Vec3(u(rng), u(rng), u(rng));
    }
    BondState& b = s_.bonds;
    for (int32_t k = 0; k < m_.n_bonds0(); ++k) {
      b.us[k] = 1e-7 * Vec3(u(rng), u(rng), u(rng));
      if (k % 5 == 1) b.us_plastic[k] = 1e-8 * Vec3(u(rng), u(rng), u(rng));
      if (k % 7 == 2) b.damage[k] = 0.3 * (1.0 + u(rng));
      if (k % 11 == 3) b.gap0[k] -= 1e-5;  // opened far past the tensile strength: yields
      if (k % 13 == 4) b.broken[k] = 1;
    }
    // a bond whose centres coincide keeps its last normal
    p.x[m_.bond_j[5]] = p.x[m_.bond_i[5]];
    s_.dt_mech = 1e-6;
  }
  Model m_;
  State s_;
};

TEST_F(BondForcesTest, TheFourBondLanesGiveWhatTheLawGivesBondByBond) {
  State lanes = s_, one_by_one = s_;
  ComputeBondForces(m_, lanes);
  Model m_one = m_;
  const SameLawOneByOne law;
  m_one.bond_law = &law;
  ComputeBondForces(m_one, one_by_one);

  const BondState& a = lanes.bonds;
  const BondState& b = one_by_one.bonds;
  int yielded = 0, elastic = 0;
  for (int32_t k = 0; k < m_.n_bonds0(); ++k) {
    SCOPED_TRACE(k);
    ASSERT_EQ(a.broken[k], b.broken[k]);
    const double scale = b.force[k].norm() + 1e-30;
    EXPECT_LE((a.force[k] - b.force[k]).norm(), 1e-12 * scale);
    EXPECT_LE((a.normal[k] - b.normal[k]).norm(), 1e-15);
    EXPECT_LE((a.us[k] - b.us[k]).norm(), 1e-12 * (b.us[k].norm() + 1e-30));
    EXPECT_LE((a.us_plastic[k] - b.us_plastic[k]).norm(), 1e-12 * (b.us_plastic[k].norm() + 1e-30));
    EXPECT_NEAR(a.normal_stress[k], b.normal_stress[k], 1e-12 * std::abs(b.normal_stress[k]));
    EXPECT_NEAR(a.damage[k], b.damage[k], 1e-12);  // the law re-adds the shear increment: round-off
    if (s_.bonds.broken[k]) continue;
    (b.damage[k] > s_.bonds.damage[k] ? yielded : elastic) += 1;
  }
  // both kinds of bond were in the comparison, and the broken ones were left alone
  EXPECT_GT(yielded, 5);
  EXPECT_GT(elastic, 50);
  EXPECT_EQ(a.force[4], s_.bonds.force[4]);
  EXPECT_EQ(a.normal[5], s_.bonds.normal[5]);
}

}  // namespace
}  // namespace mudcrack
