// Tests for engine/src/step/neighbor_search.cpp.
#include "step/neighbor_search.h"

#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "lattice.h"
#include "sample/rng.h"
#include "step/mechanics.h"

namespace mudcrack {
namespace {

class NeighborSearchTest : public ::testing::Test {
 protected:
  // A random cloud (cube of side `size`) of spheres with radii r and 5r (ratio 5), a few bonded pairs.
  void MakeCloud(double size = 0.02) {
    m_ = Model();
    m_.dimension = 3;
    m_.run_hydraulics = false;
    m_.particle_density = 2000;
    m_.threads = 2;
    SplitMix64 rng(5);
    const int n = 600;
    for (int i = 0; i < n; ++i) {
      m_.position0.push_back(Vec3(rng.Uniform(0, size), rng.Uniform(0, size), rng.Uniform(0, size)));
      m_.radius0.push_back(i % 7 == 0 ? 2.5e-3 : 0.5e-3);
    }
    m_.n_particles = n;
    m_.n_soil = n - 50;  // the last 50 are boundary
    BondPairs pairs;
    FindBondPairs(m_.position0, m_.radius0, m_.n_soil, 0.05, &pairs);
    m_.bond_i = pairs.i;
    m_.bond_j = pairs.j;
    m_.bond_type = pairs.type;
    testing_lattice::SetConstantBondTables(&m_, 1e6, 1e4, 1e-5);
    m_.motion.gravity = Vec3::Zero();
    InitMechanics(m_, s_);
  }
  std::set<std::pair<int, int>> BruteForce() const {
    std::set<std::pair<int, int>> bonded, out;
    for (int32_t k = 0; k < m_.n_bonds0(); ++k)
      if (!s_.bonds.broken[k]) bonded.insert({m_.bond_i[k], m_.bond_j[k]});
    const auto& x = s_.particles.x;
    const auto& r = s_.particles.radius;
    for (int i = 0; i < m_.n_particles; ++i)
      for (int j = i + 1; j < m_.n_particles; ++j) {
        if (i >= m_.n_soil && j >= m_.n_soil) continue;
        if ((x[i] - x[j]).norm() < r[i] + r[j] + s_.contacts.skin && !bonded.count({i, j})) out.insert({i, j});
      }
    return out;
  }
  Model m_;
  State s_;
};

TEST_F(NeighborSearchTest, CandidatesMatchBruteForceForRadiusRatioFive) {
  MakeCloud(0.012);
  ASSERT_GT(m_.n_bonds0(), 10);
  std::set<std::pair<int, int>> got;
  for (size_t k = 0; k < s_.contacts.i.size(); ++k) {
    got.insert({s_.contacts.i[k], s_.contacts.j[k]});
    if (k > 0) {
      EXPECT_TRUE(s_.contacts.i[k - 1] < s_.contacts.i[k] ||
                  (s_.contacts.i[k - 1] == s_.contacts.i[k] && s_.contacts.j[k - 1] < s_.contacts.j[k]));
    }
  }
  EXPECT_EQ(got, BruteForce());
  EXPECT_GT(got.size(), 30u);
  int mixed = 0;  // big–small candidate pairs: the ones a cell size based on the small radius would miss
  for (const auto& [i, j] : got) mixed += (m_.radius0[i] > 1e-3) != (m_.radius0[j] > 1e-3);
  EXPECT_GT(mixed, 5);
}

TEST_F(NeighborSearchTest, TangentialHistorySurvivesARebuildAndBrokenBondsBecomeContacts) {
  MakeCloud();
  for (size_t k = 0; k < s_.contacts.i.size(); ++k) s_.contacts.shear[k] = Vec3(k, 0, 0);
  const auto i0 = s_.contacts.i, j0 = s_.contacts.j;
  s_.bonds.broken[0] = 1;  // a broken bond's pair must appear as a contact candidate
  BuildNeighborList(m_, s_);
  size_t carried = 0;
  for (size_t k = 0; k < s_.contacts.i.size(); ++k) {
    for (size_t a = 0; a < i0.size(); ++a)
      if (i0[a] == s_.contacts.i[k] && j0[a] == s_.contacts.j[k]) {
        EXPECT_EQ(s_.contacts.shear[k].x(), static_cast<double>(a));
        ++carried;
      }
  }
  EXPECT_EQ(carried, i0.size());
  EXPECT_EQ(s_.contacts.i.size(), i0.size() + 1);
  EXPECT_EQ(BruteForce().size(), s_.contacts.i.size());
}

TEST_F(NeighborSearchTest, ListIsRebuiltOnlyAfterAMoveOfHalfTheSkin) {
  MakeCloud();
  const int64_t before = s_.contacts.rebuilds;
  s_.particles.v[3] = Vec3(1.0, 0, 0);
  s_.dt_mech = 0.2 * s_.contacts.skin;  // particle 3 moves 0.2 skin per step: rebuild after the 3rd
  m_.motion.safety_factor = 0.0;        // keep dt fixed
  m_.motion.local_damping = 0.0;
  int rebuild_step = -1;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(StepMechanics(m_, s_, nullptr).ok());
    s_.dt_mech = 0.2 * s_.contacts.skin;
    if (s_.contacts.rebuilds > before && rebuild_step < 0) rebuild_step = k;
  }
  EXPECT_EQ(rebuild_step, 3);
}

}  // namespace
}  // namespace mudcrack
