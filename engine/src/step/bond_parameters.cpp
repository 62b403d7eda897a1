// UpdateBondParameters and UpdateContactParameters: the pairs' stiffness, strength, softening, area and
// friction from the current water content and radii (docs/model.md §4).
#include "step/bond_parameters.h"

#include <algorithm>
#include <numbers>

#include "step/integration.h"
#include "step/mass_properties.h"
#include "step/mechanics.h"
#include "step/threads.h"
#include "step/water_content.h"

namespace mudcrack {

double ContactArea(const Model& m, double ri, double rj) {
  const double r = std::min(ri, rj);
  return m.dimension == 2 ? 2.0 * r * 1.0 : std::numbers::pi * r * r;
}

void UpdateBondParameters(const Model& m, State& s) {
  const int32_t nb = m.n_bonds0();
  BondState& b = s.bonds;
  b.kn.resize(nb);
  b.strength.resize(nb);
  b.softening.resize(nb);
  b.area.resize(nb);
  const BondParams& bp = m.bond;
  const bool tables = !bp.young_modulus.empty() && !bp.tensile_strength.empty() && !bp.softening.empty();
  const float* disorder = m.bond_strength_factor.empty() ? nullptr : m.bond_strength_factor.data();
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, nb))
  for (int32_t k = 0; k < nb; ++k) {
    const int32_t i = m.bond_i[k], j = m.bond_j[k];
    const double ri = s.particles.radius[i], rj = s.particles.radius[j];
    const double w = PairWaterContent(m, s, i, j);
    double e = tables ? bp.young_modulus.At(w) : 0.0;
    double st = tables ? bp.tensile_strength.At(w) : 0.0;
    double u0 = tables ? bp.softening.At(w) : 0.0;
    if (m.bond_type[k] == BondType::kSoilBoundary) {
      e *= bp.mould_stiffness_factor;
      st *= bp.mould_strength_factor;
      u0 *= bp.mould_softening_factor;
    }
    if (disorder != nullptr) st *= disorder[k];
    b.kn[k] = e / (ri + rj);
    b.strength[k] = st;
    b.softening[k] = u0;
    b.area[k] = ContactArea(m, ri, rj);
  }
  UpdateContactParameters(m, s);
  if (s.mech.valid && static_cast<int32_t>(s.particles.stiffness.size()) == m.n_particles) {
    RefreshBondStiffness(m, s, nullptr);
    ComputeParticleStiffness(m, s);
    RefreshInertialMasses(m, s);
  }
}

void UpdateContactParameters(const Model& m, State& s) {
  const ContactState& c = s.contacts;
  MechanicsWork& w = s.mech;
  const int32_t nc = static_cast<int32_t>(c.i.size());
  w.contact_kn.resize(nc);
  w.contact_area.resize(nc);
  w.contact_friction.resize(nc);
  const BondParams& bp = m.bond;
  const FrictionParams& fp = m.friction;
  const bool table = !bp.young_modulus.empty();
#pragma omp parallel for schedule(static) num_threads(MechanicsThreads(m, nc))
  for (int32_t k = 0; k < nc; ++k) {
    const int32_t i = c.i[k], j = c.j[k];
    const double ri = s.particles.radius[i], rj = s.particles.radius[j];
    const bool mould = !(i < m.n_soil && j < m.n_soil);
    double e = table ? bp.young_modulus.At(PairWaterContent(m, s, i, j)) : 0.0;
    if (mould) e *= bp.mould_stiffness_factor;
    w.contact_kn[k] = fp.normal_stiffness_factor * e / (ri + rj);
    w.contact_area[k] = ContactArea(m, ri, rj);
    w.contact_friction[k] = mould ? fp.mould_friction : fp.friction;
  }
}

}  // namespace mudcrack
