// VisitState: every persistent field of a State, by name and the model count its length must equal, in
// one list (names as the checkpoint's datasets under /state). The checkpoint (checkpoint.cpp) writes and
// reads through it and the memory account (memory_footprint.cpp) sums the arrays it names, so a field
// added here is saved and counted alike. Not listed: State::breaks and crack_history.rises (the
// checkpoint writes them as columns) and hydraulics.solver (scratch, not saved); the memory account adds
// those itself.
#ifndef MUDCRACK_IO_STATE_FIELDS_H_
#define MUDCRACK_IO_STATE_FIELDS_H_

#include "mudcrack/state.h"

namespace mudcrack {

// Which model count an array's length must equal (or be empty).
enum class StateFieldLength { kParticles, kParticlesPlusOne, kSoil, kSoilPlusOne, kBonds, kAny };

namespace state_fields {

// VisitState's groups: each calls v(name, field, expected length) for its fields of a State (const or
// not), in the order they are written.
template <typename S, typename V>
void VisitParticlesAndBonds(S& s, V& v) {
  v("time", s.time, StateFieldLength::kAny);
  v("dt_mech", s.dt_mech, StateFieldLength::kAny);
  v("force_scale", s.force_scale, StateFieldLength::kAny);
  auto& p = s.particles;
  v("particles/x", p.x, StateFieldLength::kParticles);
  v("particles/v", p.v, StateFieldLength::kParticles);
  v("particles/omega", p.omega, StateFieldLength::kParticles);
  v("particles/force", p.force, StateFieldLength::kParticles);
  v("particles/torque", p.torque, StateFieldLength::kParticles);
  v("particles/radius", p.radius, StateFieldLength::kParticles);
  v("particles/mass", p.mass, StateFieldLength::kParticles);
  v("particles/inertia", p.inertia, StateFieldLength::kParticles);
  v("particles/stiffness", p.stiffness, StateFieldLength::kParticles);
  auto& b = s.bonds;
  v("bonds/broken", b.broken, StateFieldLength::kBonds);
  v("bonds/gap0", b.gap0, StateFieldLength::kBonds);
  v("bonds/un_plastic", b.un_plastic, StateFieldLength::kBonds);
  v("bonds/us", b.us, StateFieldLength::kBonds);
  v("bonds/us_plastic", b.us_plastic, StateFieldLength::kBonds);
  v("bonds/plastic_n", b.plastic_n, StateFieldLength::kBonds);
  v("bonds/plastic_s", b.plastic_s, StateFieldLength::kBonds);
  v("bonds/damage", b.damage, StateFieldLength::kBonds);
  v("bonds/mode_angle", b.mode_angle, StateFieldLength::kBonds);
  v("bonds/normal_stress", b.normal_stress, StateFieldLength::kBonds);
  v("bonds/force", b.force, StateFieldLength::kBonds);
  v("bonds/normal", b.normal, StateFieldLength::kBonds);
  v("bonds/kn", b.kn, StateFieldLength::kBonds);
  v("bonds/strength", b.strength, StateFieldLength::kBonds);
  v("bonds/softening", b.softening, StateFieldLength::kBonds);
  v("bonds/area", b.area, StateFieldLength::kBonds);
}

template <typename S, typename V>
void VisitContactsAndWater(S& s, V& v) {
  auto& c = s.contacts;
  v("contacts/i", c.i, StateFieldLength::kAny);
  v("contacts/j", c.j, StateFieldLength::kAny);
  v("contacts/shear", c.shear, StateFieldLength::kAny);
  v("contacts/force", c.force, StateFieldLength::kAny);
  v("contacts/x_at_build", c.x_at_build, StateFieldLength::kParticles);
  v("contacts/r_at_build", c.r_at_build, StateFieldLength::kParticles);
  v("contacts/skin", c.skin, StateFieldLength::kAny);
  v("contacts/rebuilds", c.rebuilds, StateFieldLength::kAny);
  auto& h = s.hydraulics;
  v("hydraulics/water", h.water, StateFieldLength::kSoil);
  v("hydraulics/evap_rate", h.evap_rate, StateFieldLength::kSoil);
  v("hydraulics/surface", h.surface, StateFieldLength::kSoil);
  v("hydraulics/evaporated", h.evaporated, StateFieldLength::kAny);
  v("hydraulics/shortfall", h.shortfall, StateFieldLength::kAny);
  v("hydraulics/water_initial", h.water_initial, StateFieldLength::kAny);
  v("hydraulics/last_dt", h.last_dt, StateFieldLength::kAny);
  v("hydraulics/theta", h.theta, StateFieldLength::kSoil);
  v("hydraulics/micro_diffusivity", h.micro_diffusivity, StateFieldLength::kSoil);
  v("hydraulics/conductance", h.conductance, StateFieldLength::kBonds);
  v("hydraulics/demand", h.demand, StateFieldLength::kSoil);
  v("hydraulics/bond_offset", h.bond_offset, StateFieldLength::kSoilPlusOne);
  v("hydraulics/bond_list", h.bond_list, StateFieldLength::kAny);
  // h.solver (the implicit scheme's scratch) is not saved: every entry is overwritten before it is read
  v("shrink/strain", s.shrink.strain, StateFieldLength::kSoil);
  v("shrink/radius_at_update", s.shrink.radius_at_update, StateFieldLength::kSoil);
  v("shrink/water_at_update", s.shrink.water_at_update, StateFieldLength::kSoil);
  v("shrink/time_at_update", s.shrink.time_at_update, StateFieldLength::kAny);
}

template <typename S, typename V>
void VisitCountersAndWork(S& s, V& v) {
  auto& k = s.counters;
  v("counters/hydraulic_steps", k.hydraulic_steps, StateFieldLength::kAny);
  v("counters/mechanical_steps", k.mechanical_steps, StateFieldLength::kAny);
  v("counters/relaxations", k.relaxations, StateFieldLength::kAny);
  v("counters/unconverged_relaxations", k.unconverged_relaxations, StateFieldLength::kAny);
  v("counters/fire_restarts", k.fire_restarts, StateFieldLength::kAny);
  v("counters/broken_soil_soil", k.broken_soil_soil, StateFieldLength::kAny);
  v("counters/broken_soil_boundary", k.broken_soil_boundary, StateFieldLength::kAny);
  // the mechanics work arrays are derived, but saving them too makes the restored state the saved one
  // whatever the stages choose to rebuild
  auto& w = s.mech;
  v("mech/valid", w.valid, StateFieldLength::kAny);
  v("mech/rebuild_contacts", w.rebuild_contacts, StateFieldLength::kAny);
  v("mech/bond_offset", w.bond_offset, StateFieldLength::kParticlesPlusOne);
  v("mech/bond_entry", w.bond_entry, StateFieldLength::kAny);
  v("mech/bond_intact_end", w.bond_intact_end, StateFieldLength::kParticles);
  v("mech/contact_offset", w.contact_offset, StateFieldLength::kParticlesPlusOne);
  v("mech/contact_entry", w.contact_entry, StateFieldLength::kAny);
  v("mech/contact_normal", w.contact_normal, StateFieldLength::kAny);
  v("mech/contact_kn", w.contact_kn, StateFieldLength::kAny);
  v("mech/contact_area", w.contact_area, StateFieldLength::kAny);
  v("mech/contact_friction", w.contact_friction, StateFieldLength::kAny);
  v("mech/inertial_mass", w.inertial_mass, StateFieldLength::kParticles);
  v("mech/inertial_inertia", w.inertial_inertia, StateFieldLength::kParticles);
  v("mech/bond_stiffness", w.bond_stiffness, StateFieldLength::kParticles);
  v("mech/travel_bound", w.travel_bound, StateFieldLength::kAny);
  v("mech/fire_alpha", w.fire_alpha, StateFieldLength::kAny);
  v("mech/fire_scale", w.fire_scale, StateFieldLength::kAny);
  v("mech/fire_positive", w.fire_positive, StateFieldLength::kAny);
  v("mech/unbalanced", w.unbalanced, StateFieldLength::kAny);
  v("mech/kinetic_energy", w.kinetic_energy, StateFieldLength::kAny);
  v("mech/last_rebuild_step", w.last_rebuild_step, StateFieldLength::kAny);
}

// The crack history's scalars (its rises are columns, WriteRises / ReadRises).
template <typename S, typename V>
void VisitCrackHistory(S& s, V& v) {
  auto& ch = s.crack_history;
  v("crack_history/started", ch.started, StateFieldLength::kAny);
  v("crack_history/initial_blocks", ch.initial_blocks, StateFieldLength::kAny);
  v("crack_history/max_blocks", ch.max_blocks, StateFieldLength::kAny);
  v("crack_history/network_particles", ch.network_particles, StateFieldLength::kAny);
  v("crack_history/min_block_particles", ch.min_block_particles, StateFieldLength::kAny);
  v("crack_history/search_from", ch.search_from, StateFieldLength::kAny);
}

}  // namespace state_fields

// Calls v(name, field, expected length) for every persistent field of a State (const or not).
template <typename S, typename V>
void VisitState(S& s, V&& v) {
  state_fields::VisitParticlesAndBonds(s, v);
  state_fields::VisitContactsAndWater(s, v);
  state_fields::VisitCountersAndWork(s, v);
  state_fields::VisitCrackHistory(s, v);
}

}  // namespace mudcrack

#endif  // MUDCRACK_IO_STATE_FIELDS_H_
