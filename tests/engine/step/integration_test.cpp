// Tests for engine/src/step/integration.cpp.
#include "step/integration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lattice.h"
#include "sample/rng.h"
#include "step/bond_forces.h"
#include "step/contact_forces.h"
#include "step/mechanics.h"

namespace mudcrack {
namespace {

using testing_lattice::BuildLattice;
using testing_lattice::SetConstantBondTables;

class IntegrationTest : public ::testing::Test {
 protected:
  // An undamped, weightless 5×5×5 bonded lattice (free, no boundary) with small random velocities:
  // the bonds stay elastic (amplitude ≪ σt/k_n).
  void MakeVibratingLattice(double safety, int dim = 3) {
    BuildLattice(5, 5, 5, 0.5e-3, false, dim, &m_);
    SetConstantBondTables(&m_, 20e6, 100e3, 10e-6);
    m_.motion.local_damping = 0.0;
    m_.motion.gravity = Vec3::Zero();
    m_.motion.safety_factor = safety;
    InitMechanics(m_, s_);
    SplitMix64 rng(11);
    for (int32_t i = 0; i < m_.n_soil; ++i) {
      s_.particles.v[i] = Vec3(rng.Uniform() - 0.5, dim == 3 ? rng.Uniform() - 0.5 : 0.0, rng.Uniform() - 0.5) * 1e-3;
      if (dim == 3) s_.particles.omega[i] = Vec3(rng.Uniform() - 0.5, rng.Uniform() - 0.5, rng.Uniform() - 0.5);
    }
  }
  double PotentialEnergy() const { return BondElasticEnergy(m_, s_) + ContactElasticEnergy(m_, s_); }

  Model m_;
  State s_;
};

TEST_F(IntegrationTest, UndampedBondedLatticeConservesEnergyOverTenThousandSteps) {
  // leap-frog's energy with synchronised velocities v_t = (v_{t-½} + v_{t+½})/2 has an O((ω Δt)²)
  // bounded oscillation: a step of 2 % of the critical one keeps it below 1e-4
  MakeVibratingLattice(0.02);
  const double dt = s_.dt_mech;
  double e0 = 0.0, worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const std::vector<Vec3> v_before = s_.particles.v, w_before = s_.particles.omega;
    ASSERT_TRUE(StepMechanics(m_, s_, nullptr).ok());
    const double pe = PotentialEnergy();  // at the positions this step's forces were evaluated at
    std::vector<Vec3> v(v_before.size()), w(v_before.size());
    for (size_t i = 0; i < v.size(); ++i) {
      v[i] = 0.5 * (v_before[i] + s_.particles.v[i]);
      w[i] = 0.5 * (w_before[i] + s_.particles.omega[i]);
    }
    const double e = pe + KineticEnergy(m_, s_, v, w);
    if (k == 0) e0 = e;
    worst = std::max(worst, std::abs(e - e0) / e0);
  }
  EXPECT_EQ(s_.dt_mech, dt);  // constant stiffness: constant step
  EXPECT_LT(worst, 1e-4);
  for (uint8_t b : s_.bonds.broken) EXPECT_EQ(b, 0);
}

TEST_F(IntegrationTest, LatticeIsStableAtTheCriticalStep) {
  MakeVibratingLattice(1.0);
  ASSERT_TRUE(StepMechanics(m_, s_, nullptr).ok());
  const double e0 = PotentialEnergy() + KineticEnergy(m_, s_, s_.particles.v, s_.particles.omega);
  for (int k = 0; k < 10000; ++k) ASSERT_TRUE(StepMechanics(m_, s_, nullptr).ok()) << k;
  const double e = PotentialEnergy() + KineticEnergy(m_, s_, s_.particles.v, s_.particles.omega);
  EXPECT_LT(e, 2.0 * e0);
}

TEST_F(IntegrationTest, ThreeTimesTheCriticalStepIsDetectedAsUnstableWithoutNaN) {
  MakeVibratingLattice(3.0);
  Status st;
  int k = 0;
  for (; k < 10000 && st.ok(); ++k) st = StepMechanics(m_, s_, nullptr);
  ASSERT_EQ(st.code(), Status::Code::kUnstable);
  EXPECT_LT(k, 10000);
  EXPECT_NE(st.message().find("mechanical step"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("particle"), std::string::npos);
  EXPECT_NE(st.message().find("half its radius"), std::string::npos);
  for (const Vec3& x : s_.particles.x) ASSERT_TRUE(std::isfinite(x.squaredNorm()));
  for (double f : s_.bonds.normal_stress) ASSERT_TRUE(std::isfinite(f));
}

TEST_F(IntegrationTest, CriticalStepFollowsEquation41) {
  MakeVibratingLattice(0.5);
  // an interior particle has 6 bonds: k = 6 K_n (1 + 1/k*), m = ρ 4/3 π r³
  const double r = 0.5e-3;
  const double kn = 20e6 / (2 * r) * M_PI * r * r;
  const double mass = 2000.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double k = 6 * kn * 1.5;
  const double dt_trans = std::sqrt(mass / k);
  // rotation: I = 0.4 m r², k_rot = 6 K_s r² → √(0.4 m / (6 K_n / 2)) = √(0.8/1.5) × dt_trans < dt_trans
  const double dt_rot = std::sqrt(0.4 * mass / (6 * kn * 0.5));
  EXPECT_NEAR(s_.dt_mech, 0.5 * std::min(dt_trans, dt_rot), 1e-12 * dt_trans);
}

TEST_F(IntegrationTest, DiscsMoveOnlyInTheXzPlaneAndRotateOnlyAboutY) {
  MakeVibratingLattice(0.3, 2);
  for (int32_t i = 0; i < m_.n_soil; ++i) s_.particles.v[i].y() = 1e-3;  // would leave the plane
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(StepMechanics(m_, s_, nullptr).ok());
  for (int32_t i = 0; i < m_.n_particles; ++i) {
    EXPECT_EQ(s_.particles.x[i].y(), 0.0);
    EXPECT_EQ(s_.particles.omega[i].x(), 0.0);
    EXPECT_EQ(s_.particles.omega[i].z(), 0.0);
  }
}

}  // namespace
}  // namespace mudcrack
