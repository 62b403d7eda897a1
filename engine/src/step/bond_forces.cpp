// ComputeBondForces: every intact bond through the bond law's batched kernel, then breakage events.
#include "step/bond_forces.h"

#include <algorithm>
#include <vector>

#include "mudcrack/contact_law.h"
#include "step/bond_batch.h"
#include "step/crack_analysis.h"
#include "step/integration.h"
#include "step/neighbor_search.h"
#include "step/threads.h"
#include "step/water_content.h"

namespace mudcrack {
namespace {

constexpr int32_t kBondChunk = 512;  // bonds per call of the law's ComputeBonds (a multiple of 4)

}  // namespace

void ComputeBondForces(const Model& m, State& s) {
  const int32_t nb = m.n_bonds0();
  const ContactLaw* law = m.bond_law != nullptr ? m.bond_law : DefaultBondLaw();
  const ParticleState& p = s.particles;
  BondState& b = s.bonds;
  const BondBatch a{&m, &b, law, s.dt_mech, 1.0 / m.bond.stiffness_ratio, m.bond.tan_friction,
                    m.bond.yield_tolerance, m.bond_i.data(), m.bond_j.data(), p.x.data(), p.v.data(),
                    p.omega.data(), p.radius.data(), b.broken.data(), b.gap0.data(), b.kn.data(),
                    b.strength.data(), b.area.data(), b.damage.data(), b.un_plastic.data(),
                    b.normal_stress.data(), b.us.data(), b.us_plastic.data(), b.normal.data(), b.force.data()};
  const int32_t chunks = (nb + kBondChunk - 1) / kBondChunk;
  int64_t newly_broken = 0;
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, nb)) reduction(+ : newly_broken)
  for (int32_t c = 0; c < chunks; ++c)
    newly_broken += law->ComputeBonds(a, c * kBondChunk, std::min(nb, (c + 1) * kBondChunk));
  if (newly_broken == 0) return;

  // events in bond order; the sample mean w once per step with breaks
  double w_sum = 0.0;
  for (int32_t i = 0; i < m.n_soil; ++i) w_sum += ParticleWaterContent(m, s, i);
  const double w_mean = m.n_soil > 0 ? w_sum / m.n_soil : 0.0;
  std::vector<int32_t> fresh;
  for (int32_t k = 0; k < nb; ++k) {
    if (b.broken[k] != 2) continue;
    b.broken[k] = 1;
    fresh.push_back(k);
    BreakEvent e;
    e.bond = k;
    e.i = m.bond_i[k];
    e.j = m.bond_j[k];
    e.type = m.bond_type[k];
    e.mode = ClassifyBreakMode(b.mode_angle[k]);
    e.time = s.time;
    e.step = s.counters.mechanical_steps;
    e.w = PairWaterContent(m, s, e.i, e.j);
    e.w_mean = w_mean;
    const double ri = p.radius[e.i], rj = p.radius[e.j];
    const double dist = (p.x[e.j] - p.x[e.i]).norm();
    e.position = p.x[e.i] + (ri + 0.5 * (dist - ri - rj)) * b.normal[k];
    s.breaks.push_back(e);
    if (e.type == BondType::kSoilSoil) {
      ++s.counters.broken_soil_soil;
    } else {
      ++s.counters.broken_soil_boundary;
    }
  }
  AddBrokenBondContacts(m, s, fresh);
  RefreshBondStiffness(m, s, &fresh);
}

double BondElasticEnergy(const Model& m, const State& s) {
  const BondState& b = s.bonds;
  double e = 0.0;
  for (int32_t k = 0; k < m.n_bonds0(); ++k) {
    if (b.broken[k] || !(b.kn[k] > 0.0)) continue;
    // from the stresses of the last evaluation: ½ A σ²/k_eff for the normal and the shear part
    const double xi = 1.0 - b.damage[k];
    const double sn = b.normal_stress[k];
    const double kn_eff = sn > 0.0 ? xi * b.kn[k] : b.kn[k];
    const double ks_eff = xi * b.kn[k] / m.bond.stiffness_ratio;
    const Vec3 fs = b.force[k] - b.force[k].dot(b.normal[k]) * b.normal[k];
    const double ss = fs.norm() / b.area[k];
    if (kn_eff > 0.0) e += 0.5 * b.area[k] * sn * sn / kn_eff;
    if (ks_eff > 0.0) e += 0.5 * b.area[k] * ss * ss / ks_eff;
  }
  return e;
}

}  // namespace mudcrack
