// The fixture the crack-analysis tests share: the 40 × 6 × 4 lattice of lattice_sample.h, a bonded chain,
// the cut bonds of a crack growing down from the surface, and the whole-depth block network.
#ifndef MUDCRACK_TESTS_ENGINE_STEP_CRACK_LATTICE_TEST_H_
#define MUDCRACK_TESTS_ENGINE_STEP_CRACK_LATTICE_TEST_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "../io/lattice_sample.h"
#include "step/crack_analysis.h"

namespace mudcrack {
namespace testing {

class CrackLatticeTest : public ::testing::Test {
 protected:
  static constexpr double kH = 1e-3;  // lattice spacing [m]
  void SetUp() override { lat_ = MakeLattice(40, 6, 4, kH, 0.75 * kH, &m_, &s_); }
  // A chain of n soil particles along x, bonded to their neighbours (no boundary).
  static void MakeChain(int n, Model* m, State* s) {
    m->n_soil = m->n_particles = n;
    m->radius0.assign(n, 0.5 * kH);
    m->position0.clear();
    for (int i = 0; i < n; ++i) m->position0.emplace_back(i * kH, 0, 0);
    for (int i = 0; i + 1 < n; ++i) {
      m->bond_i.push_back(i);
      m->bond_j.push_back(i + 1);
      m->bond_type.push_back(BondType::kSoilSoil);
    }
    s->bonds.broken.assign(n - 1, 0);
    s->particles.x = m->position0;
    s->particles.radius = m->radius0;
  }
  // The soil–soil bonds crossing the plane x = x_cut between particles whose initial centre is at
  // or above z_min, the highest layer first (a crack growing down from the surface).
  static std::vector<int32_t> BondsCrossingXFromTheTop(const Model& m, double x_cut, double z_min) {
    std::vector<int32_t> out;
    for (int32_t b : BondsCrossingX(m, x_cut))
      if (m.position0[m.bond_i[b]].z() >= z_min && m.position0[m.bond_j[b]].z() >= z_min) out.push_back(b);
    std::stable_sort(out.begin(), out.end(), [&](int32_t a, int32_t b) {
      return m.position0[m.bond_i[a]].z() > m.position0[m.bond_i[b]].z();
    });
    return out;
  }
  // An analyzer whose block network is the whole depth (the definition before macro_depth_fraction).
  static CrackAnalysisOptions WholeDepth() {
    CrackAnalysisOptions o;
    o.macro_depth_fraction = 1.0;
    return o;
  }
  Model m_;
  State s_;
  Lattice lat_;
};

}  // namespace testing
}  // namespace mudcrack

#endif  // MUDCRACK_TESTS_ENGINE_STEP_CRACK_LATTICE_TEST_H_
