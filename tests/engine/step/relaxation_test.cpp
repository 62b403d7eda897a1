// Tests for engine/src/step/relaxation.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lattice.h"
#include "mudcrack/relaxation_method.h"
#include "sample/packing.h"
#include "step/adjacency.h"
#include "step/integration.h"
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

TEST_F(RelaxationTest, ARelaxationStoppedByTheStepCapIsCountedAsUnconverged) {
  RelaxReport rep;
  ASSERT_TRUE(RelaxToEquilibrium(m_, s_, nullptr, &rep).ok());
  ASSERT_TRUE(rep.converged);
  EXPECT_EQ(s_.counters.unconverged_relaxations, 0);
  // shrink every soil particle by 1 %: five steps cannot settle that
  for (int32_t i = 0; i < m_.n_soil; ++i) s_.particles.radius[i] *= 0.99;
  m_.motion.relax_max_steps = 5;
  ASSERT_TRUE(RelaxToEquilibrium(m_, s_, nullptr, &rep).ok());
  EXPECT_FALSE(rep.converged);
  EXPECT_EQ(rep.steps, 5);
  EXPECT_EQ(s_.counters.relaxations, 2);
  EXPECT_EQ(s_.counters.unconverged_relaxations, 1);
}

TEST_F(RelaxationTest, ARampMovesTheRadiiToTheirNewValuesAndTheRelaxationEndsOnlyAfterIt) {
  RelaxReport rep;
  ASSERT_TRUE(RelaxToEquilibrium(m_, s_, nullptr, &rep).ok());
  ASSERT_TRUE(rep.converged);
  const std::vector<double> from(s_.particles.radius.begin(), s_.particles.radius.begin() + m_.n_soil);
  for (int32_t i = 0; i < m_.n_soil; ++i) s_.particles.radius[i] *= 0.999;
  const std::vector<double> target = s_.particles.radius;
  // a relaxation capped at half the ramp's length
  State half = s_;
  m_.motion.relax_max_steps = 40;
  const RadiusRamp ramp{&from, 80};
  ASSERT_TRUE(RelaxToEquilibrium(m_, half, nullptr, &rep, nullptr, &ramp).ok());
  EXPECT_EQ(rep.steps, 40);
  // stopped early: the radii are put at their new values all the same
  for (int32_t i = 0; i < m_.n_soil; ++i) EXPECT_EQ(half.particles.radius[i], target[i]) << i;
  // a shrinkage of 0.1 % that settles in fewer steps than the ramp still takes the ramp's steps
  m_.motion.relax_max_steps = 20000;
  State free_ = s_;
  ASSERT_TRUE(RelaxToEquilibrium(m_, free_, nullptr, &rep).ok());
  ASSERT_TRUE(rep.converged);
  const RadiusRamp slow{&from, rep.steps + 200};
  ASSERT_TRUE(RelaxToEquilibrium(m_, s_, nullptr, &rep, nullptr, &slow).ok());
  EXPECT_TRUE(rep.converged);
  EXPECT_GE(rep.steps, slow.steps);
  for (int32_t i = 0; i < m_.n_soil; ++i) ASSERT_EQ(s_.particles.radius[i], target[i]) << i;
  // and reaches the same equilibrium as the radius change applied at once
  double gap = 0.0, settle = 0.0;
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    gap = std::max(gap, (s_.particles.x[i] - free_.particles.x[i]).norm());
    settle = std::max(settle, std::abs(m_.position0[i].z() - free_.particles.x[i].z()));
  }
  EXPECT_LT(gap, 0.02 * settle) << "largest difference " << gap << " m, largest settlement " << settle << " m";
}

TEST_F(RelaxationTest, ARampWithTheLastBondParametersMovesThemAlongAndEndsOnTheNewOnes) {
  RelaxReport rep;
  ASSERT_TRUE(RelaxToEquilibrium(m_, s_, nullptr, &rep).ok());
  const std::vector<double> from(s_.particles.radius.begin(), s_.particles.radius.begin() + m_.n_soil);
  const BondParameterSet then{s_.bonds.kn, s_.bonds.strength, s_.bonds.softening, s_.bonds.area};
  // the new state: 0.1 % smaller, bonds 10 % stiffer and 20 % stronger
  for (int32_t i = 0; i < m_.n_soil; ++i) s_.particles.radius[i] *= 0.999;
  for (auto& k : s_.bonds.kn) k *= 1.1;
  for (auto& c : s_.bonds.strength) c *= 1.2;
  const BondParameterSet now{s_.bonds.kn, s_.bonds.strength, s_.bonds.softening, s_.bonds.area};
  const RadiusRamp ramp{&from, 160, &then};
  // a relaxation stopped by its cap in the middle of the ramp still ends on the new parameters
  State half = s_;
  m_.motion.relax_max_steps = 80;
  ASSERT_TRUE(RelaxToEquilibrium(m_, half, nullptr, &rep, nullptr, &ramp).ok());
  for (size_t k = 0; k < now.kn.size(); ++k) {
    ASSERT_EQ(half.bonds.kn[k], now.kn[k]) << k;
    ASSERT_EQ(half.bonds.strength[k], now.strength[k]) << k;
  }
  // the full ramp ends exactly on the new parameters, and a relaxation with it reaches about the same
  // equilibrium as one that had the new parameters throughout
  m_.motion.relax_max_steps = 20000;
  State free_ = s_;
  ASSERT_TRUE(RelaxToEquilibrium(m_, free_, nullptr, &rep, nullptr, &ramp).ok() && rep.converged);
  const RadiusRamp radii_only{&from, 160};
  ASSERT_TRUE(RelaxToEquilibrium(m_, s_, nullptr, &rep, nullptr, &radii_only).ok() && rep.converged);
  for (size_t k = 0; k < now.kn.size(); ++k) {
    ASSERT_EQ(free_.bonds.kn[k], now.kn[k]) << k;
    ASSERT_EQ(free_.bonds.strength[k], now.strength[k]) << k;
    ASSERT_EQ(free_.bonds.softening[k], now.softening[k]) << k;
    ASSERT_EQ(free_.bonds.area[k], now.area[k]) << k;
  }
  double gap = 0.0, settle = 0.0;
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    gap = std::max(gap, (s_.particles.x[i] - free_.particles.x[i]).norm());
    settle = std::max(settle, std::abs(m_.position0[i].z() - free_.particles.x[i].z()));
  }
  EXPECT_GT(gap, 0.0) << "the softer path of the parameters' ramp leaves its mark on the positions";
  EXPECT_LT(gap, 0.02 * settle) << "largest difference " << gap << " m, largest settlement " << settle << " m";
}

// A packed layer without walls (a fixed base under it), particles of radius r_min to 0.7 mm [m].
PackingSpec LayerSpec(double length, double width, double height, double r_min, uint64_t seed) {
  PackingSpec spec;
  spec.length = length;
  spec.width = width;
  spec.height = height;
  spec.r_min = r_min;
  spec.r_max = 0.7e-3;
  spec.walls = false;
  spec.seed = seed;
  return spec;
}

// The packing as a dry bonded layer: every close pair bonded, density 2000 kg/m³; the bond tables,
// loads and relaxation are the caller's.
Model BondedLayer(const Packing& pk) {
  Model m;
  m.run_hydraulics = false;
  m.particle_density = 2000;
  m.n_particles = pk.size();
  m.n_soil = pk.n_soil;
  m.position0 = pk.position;
  m.radius0 = pk.radius;
  BondPairs pairs;
  FindBondPairs(pk, 0.05, &pairs);
  m.bond_i = pairs.i;
  m.bond_j = pairs.j;
  m.bond_type = pairs.type;
  return m;
}

// A bonded packed layer (radius ratio 2) on a fixed base settling under gravity with the given
// relaxation method; returns the steps used and the mean settlement of the soil.
void SettleLayer(const std::string& relaxation, RelaxReport* rep, double* settlement, double tol = 1e-3,
                 double fire_max_step = 1.0, double* largest_step_ratio = nullptr, int64_t fire_restart_steps = 0) {
  static Packing pk;
  if (pk.size() == 0) {
    ASSERT_TRUE(GeneratePacking(LayerSpec(10e-3, 6e-3, 6e-3, 0.35e-3, 4), &pk).ok());
  }
  Model m = BondedLayer(pk);
  SetConstantBondTables(&m, 1e6, 1e6, 1e-4);  // strong: nothing breaks
  m.motion.gravity = Vec3(0, 0, -1000.0);
  ASSERT_TRUE(UseRelaxationMethod(relaxation, &m.motion)) << relaxation;
  m.motion.relax_tolerance = tol;
  m.motion.relax_max_steps = 200000;
  m.motion.fire_max_step = fire_max_step;
  m.motion.fire_restart_steps = fire_restart_steps;
  m.threads = 1;
  State s;
  InitMechanics(m, s);
  if (largest_step_ratio != nullptr) {
    // step by step: the largest Δt over the relaxation against the critical step √(m/k) of that moment
    *largest_step_ratio = 0.0;
    *rep = RelaxReport();
    while (rep->steps < m.motion.relax_max_steps && !rep->converged) {
      const double critical = CriticalTimeStep(m, s) / m.motion.safety_factor;
      if (critical > 0.0) *largest_step_ratio = std::max(*largest_step_ratio, s.dt_mech / critical);
      ASSERT_TRUE(StepMechanics(m, s, nullptr).ok());
      ++rep->steps;
      rep->unbalanced = s.mech.unbalanced;
      rep->converged = rep->unbalanced < tol;
    }
  } else {
    ASSERT_TRUE(RelaxToEquilibrium(m, s, nullptr, rep).ok());
  }
  double sum = 0.0;
  for (int32_t i = 0; i < m.n_soil; ++i) sum += m.position0[i].z() - s.particles.x[i].z();
  *settlement = sum / m.n_soil;
}

// Settles the layer with the slower and the faster method: both converge, to settlements within
// `rel` of each other, the faster in fewer steps.
void ExpectSameSettlementInFewerSteps(const std::string& slower, const std::string& faster, double tol, double rel) {
  RelaxReport a, b;
  double d_a = 0.0, d_b = 0.0;
  SettleLayer(slower, &a, &d_a, tol);
  SettleLayer(faster, &b, &d_b, tol);
  ASSERT_TRUE(a.converged) << slower << ": unbalanced " << a.unbalanced << " after " << a.steps;
  ASSERT_TRUE(b.converged) << faster << ": unbalanced " << b.unbalanced << " after " << b.steps;
  EXPECT_GT(d_a, 0.0);
  EXPECT_NEAR(d_b, d_a, rel * d_a);
  EXPECT_LT(b.steps, a.steps) << slower << " " << a.steps << " steps, " << faster << " " << b.steps;
}

TEST_F(RelaxationTest, DensityScalingReachesTheSameEquilibriumInFewerSteps) {
  ExpectSameSettlementInFewerSteps("local-damping", "density-scaling", 1e-3, 0.02);
}

TEST_F(RelaxationTest, FireReachesTheSameEquilibriumInFewerSteps) {
  // at a tight tolerance: FIRE's path differs, and the tangential springs remember paths, so the two
  // equilibria agree to ~0.3 % (at 1e-3 FIRE stops ~2 % short of the creeping settlement)
  ExpectSameSettlementInFewerSteps("local-damping", "fire", 1e-4, 0.01);
}

TEST_F(RelaxationTest, ScaledFireReachesTheSameEquilibriumInFewerStepsThanFire) {
  // radius ratio 2: m/k ∝ r² differs 4× between the smallest and the largest particles, so plain FIRE's
  // step is set by the small ones while the scaled masses let every particle take its own (968 steps
  // against 1862 when written)
  ExpectSameSettlementInFewerSteps("fire", "fire-scaled", 1e-4, 0.01);
}

TEST_F(RelaxationTest, AWeaklyHeldParticlePressedIntoAStiffContactStaysStableUnderScaledFire) {
  // a top particle whose bonds are all broken but one lateral bond 10⁴× softer than the rest: its
  // scaled inertial mass is 10⁴× below its neighbours', and it is pressed 5 % of its radius into the
  // particle below, a contact as stiff as a bond (sc1 at resolution 0.5 failed so at 23 h)
  ASSERT_TRUE(UseRelaxationMethod("fire-scaled", &m_.motion));
  s_ = State();
  InitMechanics(m_, s_);
  const double r = 0.5e-3;
  int32_t q = -1;
  for (int32_t i = 0; i < m_.n_soil; ++i)
    if (std::abs(m_.position0[i].x() - 4 * r) < 1e-9 && std::abs(m_.position0[i].y() - 4 * r) < 1e-9 &&
        std::abs(m_.position0[i].z() - 10 * r) < 1e-9)
      q = i;
  ASSERT_GE(q, 0);
  int32_t kept = -1;
  for (int32_t b = 0; b < m_.n_bonds0(); ++b) {
    if (m_.bond_i[b] != q && m_.bond_j[b] != q) continue;
    const int32_t other = m_.bond_i[b] == q ? m_.bond_j[b] : m_.bond_i[b];
    if (kept < 0 && std::abs(m_.position0[other].z() - m_.position0[q].z()) < 1e-9) {
      kept = b;
      s_.bonds.kn[b] *= 1e-4;
    } else {
      s_.bonds.broken[b] = 1;
      s_.bonds.damage[b] = 1.0;
    }
  }
  ASSERT_GE(kept, 0);
  s_.particles.x[q].z() -= 0.05 * r;
  s_.particles.stiffness.clear();  // the adjacency, stiffness and scaled masses follow the new bonds
  s_.mech.valid = false;
  EnsureMechanicsWork(m_, s_);
  const double mass_before = s_.mech.inertial_mass[q];
  ASSERT_LT(mass_before, 1e-3 * s_.particles.mass[q]) << "scaled down far below the physical mass";

  RelaxReport rep;
  const Status st = RelaxToEquilibrium(m_, s_, nullptr, &rep);
  ASSERT_TRUE(st.ok()) << st.ToString();
  EXPECT_TRUE(rep.converged) << "unbalanced " << rep.unbalanced << " after " << rep.steps;
  EXPECT_GT(s_.mech.inertial_mass[q], 100.0 * mass_before) << "raised when the contact met it";
  // it ends resting on the particle below: no longer pressed 5 % into it, nor flung away
  const double above = s_.particles.x[q].z() - (m_.position0[q].z() - 2 * r);
  EXPECT_GT(s_.particles.x[q].z(), m_.position0[q].z() - 0.05 * r);
  EXPECT_LT(std::abs(s_.particles.x[q].x() - m_.position0[q].x()), 0.1 * r);
  EXPECT_GT(above, 1.9 * r);
}

TEST_F(RelaxationTest, FireStepsNeverExceedTheirCapAndALargerCapConvergesInFewerSteps) {
  RelaxReport small, large;
  double d_small = 0.0, d_large = 0.0, ratio_small = 0.0, ratio_large = 0.0;
  SettleLayer("fire", &small, &d_small, 1e-3, 0.6, &ratio_small);
  SettleLayer("fire", &large, &d_large, 1e-3, 1.2, &ratio_large);
  ASSERT_TRUE(small.converged);
  ASSERT_TRUE(large.converged);
  EXPECT_LE(ratio_small, 0.6 * (1.0 + 1e-9));
  EXPECT_LE(ratio_large, 1.2 * (1.0 + 1e-9));
  EXPECT_GT(ratio_large, 0.6);  // FIRE did grow its step past the smaller cap
  EXPECT_LT(large.steps, small.steps);
  EXPECT_NEAR(d_large, d_small, 0.03 * d_small);
}

TEST_F(RelaxationTest, AStalledFireRelaxationIsRestartedAndReachesTheSameEquilibrium) {
  RelaxReport plain, restarted;
  double d_plain = 0.0, d_restarted = 0.0;
  SettleLayer("fire-scaled", &plain, &d_plain, 1e-4);
  // a restart after 10 steps without a new minimum of the ratio (quick's 20 never fires in this small
  // layer, whose ratio falls steadily)
  SettleLayer("fire-scaled", &restarted, &d_restarted, 1e-4, 1.0, nullptr, 10);
  ASSERT_TRUE(plain.converged);
  ASSERT_TRUE(restarted.converged) << "unbalanced " << restarted.unbalanced << " after " << restarted.steps;
  EXPECT_EQ(plain.fire_restarts, 0);
  EXPECT_GT(restarted.fire_restarts, 0);
  EXPECT_NEAR(d_restarted, d_plain, 0.01 * d_plain);
}

TEST_F(RelaxationTest, AFireRestartStopsTheSoilAndHalvesTheStep) {
  ASSERT_TRUE(UseRelaxationMethod("fire", &m_.motion));
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(StepMechanics(m_, s_, nullptr).ok());
  const double dt = s_.dt_mech, scale = s_.mech.fire_scale;
  double moving = 0.0;
  for (int32_t i = 0; i < m_.n_soil; ++i) moving = std::max(moving, s_.particles.v[i].norm());
  ASSERT_GT(moving, 0.0);
  s_.mech.fire_alpha = 0.05;
  RestartFire(m_, s_);
  for (int32_t i = 0; i < m_.n_soil; ++i) {
    EXPECT_EQ(s_.particles.v[i], Vec3::Zero());
    EXPECT_EQ(s_.particles.omega[i], Vec3::Zero());
  }
  EXPECT_DOUBLE_EQ(s_.dt_mech, 0.5 * dt);
  EXPECT_DOUBLE_EQ(s_.mech.fire_scale, 0.5 * scale);
  EXPECT_DOUBLE_EQ(s_.mech.fire_alpha, 0.1);
  EXPECT_EQ(s_.mech.fire_positive, 0);
}

// A packed layer on a fixed base with weak bonds and a strong pseudo-gravity: bonds break, particles
// fall and touch, so every stage (breaks, contacts, rebuilds) runs. Returns the state after `steps`.
State RunBreakingLayer(int threads, int steps) {
  // big enough (> 1024 particles and bonds) for the loops to run on 2 threads
  static Packing pk;
  if (pk.size() == 0) {
    EXPECT_TRUE(GeneratePacking(LayerSpec(26e-3, 12e-3, 5e-3, 0.45e-3, 3), &pk).ok());
  }
  Model m = BondedLayer(pk);
  m.prescribed_velocity.assign(m.n_particles, Vec3::Zero());
  SetConstantBondTables(&m, 1e6, 2e3, 2e-6);
  m.motion.gravity = Vec3(0, 0, -2e4);
  m.threads = threads;
  State s;
  InitMechanics(m, s);
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(StepMechanics(m, s, nullptr).ok());
  return s;
}

TEST_F(RelaxationTest, StepsAreBitIdenticalForAFixedSeedAndAcrossThreadCounts) {
  const State a = RunBreakingLayer(1, 200), b = RunBreakingLayer(2, 200), c = RunBreakingLayer(2, 200);
  ASSERT_GT(a.breaks.size(), 20u) << "the scenario must break bonds";
  ASSERT_GT(a.particles.x.size(), 1024u) << "every loop must run on 2 threads";
  ASSERT_GT(a.contacts.rebuilds, 1);
  ASSERT_EQ(a.breaks.size(), b.breaks.size());
  for (size_t k = 0; k < a.breaks.size(); ++k) EXPECT_EQ(a.breaks[k].bond, b.breaks[k].bond);
  for (size_t i = 0; i < a.particles.x.size(); ++i) {
    ASSERT_EQ(a.particles.x[i], b.particles.x[i]) << "particle " << i;
    ASSERT_EQ(b.particles.x[i], c.particles.x[i]) << "particle " << i;
    ASSERT_EQ(a.particles.omega[i], b.particles.omega[i]) << "particle " << i;
  }
  EXPECT_EQ(a.bonds.damage, b.bonds.damage);
  EXPECT_EQ(a.dt_mech, b.dt_mech);
  EXPECT_EQ(a.mech.unbalanced, b.mech.unbalanced);
}

}  // namespace
}  // namespace mudcrack
