// ComputeBondThroughLaw, and ContactLaw::ComputeBonds' default: bond by bond through the law's Compute.
#include "step/bond_batch.h"

namespace mudcrack {

int64_t ComputeBondThroughLaw(const BondBatch& a, int32_t k, const BondKinematics& kin) {
  BondState& b = *a.b;
  ContactInput in;
  in.un = kin.un;
  in.dus = kin.dus;
  in.normal = kin.n;
  in.pair.kn = a.kn[k];
  in.pair.area = a.area[k];
  in.pair.strength = a.strength[k];
  in.pair.softening = b.softening[k];
  in.bond = &a.m->bond;
  in.friction = &a.m->friction;
  ContactHistory h;
  h.un_plastic = a.un_plastic[k];
  h.us = kin.us - kin.dus;  // the law adds this step's increment
  h.us_plastic = kin.usp;
  h.plastic_n = b.plastic_n[k];
  h.plastic_s = b.plastic_s[k];
  h.damage = a.damage[k];
  h.mode_angle = b.mode_angle[k];
  const ContactForce f = a.law->Compute(in, h);
  a.un_plastic[k] = h.un_plastic;
  a.us[k] = h.us;
  a.us_plastic[k] = h.us_plastic;
  b.plastic_n[k] = h.plastic_n;
  b.plastic_s[k] = h.plastic_s;
  a.damage[k] = h.damage;
  b.mode_angle[k] = h.mode_angle;
  a.normal[k] = kin.n;
  a.normal_stress[k] = f.sigma_n;
  if (f.broken) {
    a.broken[k] = 2;
    a.force[k].setZero();
    return 1;
  }
  a.force[k] = f.force;
  return 0;
}

int64_t ContactLaw::ComputeBonds(const BondBatch& batch, int32_t k0, int32_t k1) const {
  int64_t newly_broken = 0;
  for (int32_t k = k0; k < k1; ++k)
    if (!batch.broken[k]) newly_broken += ComputeBondThroughLaw(batch, k, BondKinematicsOf(batch, k));
  return newly_broken;
}

}  // namespace mudcrack
