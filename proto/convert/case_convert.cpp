// Case message <-> engine CaseSpec, field by field, and the complete protobuf JSON form of a case.
// Every field of mudcrack/case.h appears once in each direction; case_convert_test round-trips all.
#include "case_convert.h"

#include <google/protobuf/util/json_util.h>

namespace mudcrack {
namespace {

void TableToProto(const CaseTable& t, v1::Table* out) {
  out->Clear();
  for (double x : t.x) out->add_x(x);
  for (double y : t.y) out->add_y(y);
}

CaseTable TableFromProto(const v1::Table& p) {
  CaseTable t;
  t.x.assign(p.x().begin(), p.x().end());
  t.y.assign(p.y().begin(), p.y().end());
  return t;
}

}  // namespace

void CaseToProto(const CaseSpec& c, v1::Case* out) {
  out->Clear();
  out->set_preset(c.preset);
  out->set_scene(c.scene);
  out->set_fidelity(c.fidelity);
  out->set_resolution(c.resolution);
  out->set_seed(c.seed);
  out->set_threads(c.threads);

  v1::Geometry* g = out->mutable_geometry();
  g->set_mould(c.geometry.mould);
  g->set_length_mm(c.geometry.length_mm);
  g->set_width_mm(c.geometry.width_mm);
  g->set_diameter_mm(c.geometry.diameter_mm);
  g->set_height_mm(c.geometry.height_mm);
  g->set_r_min_mm(c.geometry.r_min_mm);
  g->set_r_max_mm(c.geometry.r_max_mm);
  g->set_dimension(c.geometry.dimension);
  g->set_boundary_layers(c.geometry.boundary_layers);

  v1::Soil* so = out->mutable_soil();
  so->set_w0_pct(c.soil.w0_pct);
  so->set_specific_gravity(c.soil.specific_gravity);
  so->set_water_density(c.soil.water_density);
  so->set_shrinkage_coefficient(c.soil.shrinkage_coefficient);
  so->set_shrinkage_limit_pct(c.soil.shrinkage_limit_pct);

  v1::Hydraulics* h = out->mutable_hydraulics();
  h->set_law(c.hydraulics.law);
  h->set_theta_s(c.hydraulics.theta_s);
  h->set_theta_r(c.hydraulics.theta_r);
  h->set_alpha(c.hydraulics.alpha);
  h->set_alpha_unit(c.hydraulics.alpha_unit);
  h->set_n(c.hydraulics.n);
  h->set_ks_m_per_h(c.hydraulics.ks_m_per_h);
  h->set_constant_diffusivity_mm2_per_h(c.hydraulics.constant_diffusivity_mm2_per_h);
  h->set_saturation_guard(c.hydraulics.saturation_guard);
  h->set_fourier_number(c.hydraulics.fourier_number);
  h->set_max_step_s(c.hydraulics.max_step_s);
  h->set_scheme(c.hydraulics.scheme);

  v1::Evaporation* e = out->mutable_evaporation();
  TableToProto(c.evaporation.rate_mm_per_h, e->mutable_rate_mm_per_h());
  e->set_crack_flux_factor(c.evaporation.crack_flux_factor);
  e->set_crack_open_gap(c.evaporation.crack_open_gap);
  e->set_enabled(c.evaporation.enabled);

  v1::Bond* b = out->mutable_bond();
  b->set_law(c.bond.law);
  TableToProto(c.bond.young_modulus_kpa, b->mutable_young_modulus_kpa());
  TableToProto(c.bond.tensile_strength_kpa, b->mutable_tensile_strength_kpa());
  TableToProto(c.bond.softening_um, b->mutable_softening_um());
  b->set_stiffness_ratio(c.bond.stiffness_ratio);
  b->set_tan_friction(c.bond.tan_friction);
  b->set_tan_dilatancy(c.bond.tan_dilatancy);
  b->set_break_damage(c.bond.break_damage);
  b->set_mould_stiffness_factor(c.bond.mould_stiffness_factor);
  b->set_mould_strength_factor(c.bond.mould_strength_factor);
  b->set_mould_softening_factor(c.bond.mould_softening_factor);
  b->set_bond_gap_tolerance(c.bond.bond_gap_tolerance);
  b->set_yield_tolerance(c.bond.yield_tolerance);

  v1::Contact* ct = out->mutable_contact();
  ct->set_law(c.contact.law);
  ct->set_normal_stiffness_factor(c.contact.normal_stiffness_factor);
  ct->set_stiffness_ratio(c.contact.stiffness_ratio);
  ct->set_friction(c.contact.friction);
  ct->set_mould_friction(c.contact.mould_friction);

  v1::Motion* m = out->mutable_motion();
  m->set_local_damping(c.motion.local_damping);
  m->set_gravity_m_per_s2(c.motion.gravity_m_per_s2);
  m->set_safety_factor(c.motion.safety_factor);
  m->set_relaxation(c.motion.relaxation);
  m->set_relax_tolerance(c.motion.relax_tolerance);
  m->set_relax_max_steps(c.motion.relax_max_steps);
  m->set_density(c.motion.density);
  m->set_fire_max_step(c.motion.fire_max_step);
  m->set_fire_restart_steps(c.motion.fire_restart_steps);

  v1::Coupling* cp = out->mutable_coupling();
  cp->set_radius_threshold(c.coupling.radius_threshold);
  cp->set_radius_ramp_steps(c.coupling.radius_ramp_steps);
  cp->set_hydraulics(c.coupling.hydraulics);
  cp->set_mechanics(c.coupling.mechanics);

  v1::Loading* l = out->mutable_loading();
  l->set_rate_mm_per_s(c.loading.rate_mm_per_s);
  l->set_max_displacement_mm(c.loading.max_displacement_mm);
  l->set_water_content_pct(c.loading.water_content_pct);
  l->set_notch_mm(c.loading.notch_mm);
  l->set_span_mm(c.loading.span_mm);

  v1::Output* o = out->mutable_output();
  o->set_sample_every_h(c.output.sample_every_h);
  for (double w : c.output.snapshot_w_pct) o->add_snapshot_w_pct(w);
  for (double w : c.output.crack_map_w_pct) o->add_crack_map_w_pct(w);
  o->set_hdf5(c.output.hdf5);
  o->set_png(c.output.png);
  o->set_checkpoint_every_s(c.output.checkpoint_every_s);

  v1::Stop* st = out->mutable_stop();
  st->set_end_time_h(c.stop.end_time_h);
  st->set_end_w_pct(c.stop.end_w_pct);
  st->set_max_wall_s(c.stop.max_wall_s);
}

void CaseFromProto(const v1::Case& p, CaseSpec* out) {
  CaseSpec& c = *out;
  c.preset = p.preset();
  c.scene = p.scene();
  c.fidelity = p.fidelity();
  c.resolution = p.resolution();
  c.seed = p.seed();
  c.threads = p.threads();

  const v1::Geometry& g = p.geometry();
  c.geometry.mould = g.mould();
  c.geometry.length_mm = g.length_mm();
  c.geometry.width_mm = g.width_mm();
  c.geometry.diameter_mm = g.diameter_mm();
  c.geometry.height_mm = g.height_mm();
  c.geometry.r_min_mm = g.r_min_mm();
  c.geometry.r_max_mm = g.r_max_mm();
  c.geometry.dimension = g.dimension();
  c.geometry.boundary_layers = g.boundary_layers();

  const v1::Soil& so = p.soil();
  c.soil.w0_pct = so.w0_pct();
  c.soil.specific_gravity = so.specific_gravity();
  c.soil.water_density = so.water_density();
  c.soil.shrinkage_coefficient = so.shrinkage_coefficient();
  c.soil.shrinkage_limit_pct = so.shrinkage_limit_pct();

  const v1::Hydraulics& h = p.hydraulics();
  c.hydraulics.law = h.law();
  c.hydraulics.theta_s = h.theta_s();
  c.hydraulics.theta_r = h.theta_r();
  c.hydraulics.alpha = h.alpha();
  c.hydraulics.alpha_unit = h.alpha_unit();
  c.hydraulics.n = h.n();
  c.hydraulics.ks_m_per_h = h.ks_m_per_h();
  c.hydraulics.constant_diffusivity_mm2_per_h = h.constant_diffusivity_mm2_per_h();
  c.hydraulics.saturation_guard = h.saturation_guard();
  c.hydraulics.fourier_number = h.fourier_number();
  c.hydraulics.max_step_s = h.max_step_s();
  c.hydraulics.scheme = h.scheme();

  const v1::Evaporation& e = p.evaporation();
  c.evaporation.rate_mm_per_h = TableFromProto(e.rate_mm_per_h());
  c.evaporation.crack_flux_factor = e.crack_flux_factor();
  c.evaporation.crack_open_gap = e.crack_open_gap();
  c.evaporation.enabled = e.enabled();

  const v1::Bond& b = p.bond();
  c.bond.law = b.law();
  c.bond.young_modulus_kpa = TableFromProto(b.young_modulus_kpa());
  c.bond.tensile_strength_kpa = TableFromProto(b.tensile_strength_kpa());
  c.bond.softening_um = TableFromProto(b.softening_um());
  c.bond.stiffness_ratio = b.stiffness_ratio();
  c.bond.tan_friction = b.tan_friction();
  c.bond.tan_dilatancy = b.tan_dilatancy();
  c.bond.break_damage = b.break_damage();
  c.bond.mould_stiffness_factor = b.mould_stiffness_factor();
  c.bond.mould_strength_factor = b.mould_strength_factor();
  c.bond.mould_softening_factor = b.mould_softening_factor();
  c.bond.bond_gap_tolerance = b.bond_gap_tolerance();
  c.bond.yield_tolerance = b.yield_tolerance();

  const v1::Contact& ct = p.contact();
  c.contact.law = ct.law();
  c.contact.normal_stiffness_factor = ct.normal_stiffness_factor();
  c.contact.stiffness_ratio = ct.stiffness_ratio();
  c.contact.friction = ct.friction();
  c.contact.mould_friction = ct.mould_friction();

  const v1::Motion& m = p.motion();
  c.motion.local_damping = m.local_damping();
  c.motion.gravity_m_per_s2 = m.gravity_m_per_s2();
  c.motion.safety_factor = m.safety_factor();
  c.motion.relaxation = m.relaxation();
  c.motion.relax_tolerance = m.relax_tolerance();
  c.motion.relax_max_steps = m.relax_max_steps();
  c.motion.density = m.density();
  c.motion.fire_max_step = m.fire_max_step();
  c.motion.fire_restart_steps = m.fire_restart_steps();

  const v1::Coupling& cp = p.coupling();
  c.coupling.radius_threshold = cp.radius_threshold();
  c.coupling.radius_ramp_steps = cp.radius_ramp_steps();
  c.coupling.hydraulics = cp.hydraulics();
  c.coupling.mechanics = cp.mechanics();

  const v1::Loading& l = p.loading();
  c.loading.rate_mm_per_s = l.rate_mm_per_s();
  c.loading.max_displacement_mm = l.max_displacement_mm();
  c.loading.water_content_pct = l.water_content_pct();
  c.loading.notch_mm = l.notch_mm();
  c.loading.span_mm = l.span_mm();

  const v1::Output& o = p.output();
  c.output.sample_every_h = o.sample_every_h();
  c.output.snapshot_w_pct.assign(o.snapshot_w_pct().begin(), o.snapshot_w_pct().end());
  c.output.crack_map_w_pct.assign(o.crack_map_w_pct().begin(), o.crack_map_w_pct().end());
  c.output.hdf5 = o.hdf5();
  c.output.png = o.png();
  c.output.checkpoint_every_s = o.checkpoint_every_s();

  const v1::Stop& st = p.stop();
  c.stop.end_time_h = st.end_time_h();
  c.stop.end_w_pct = st.end_w_pct();
  c.stop.max_wall_s = st.max_wall_s();
}

std::string CaseToJson(const CaseSpec& c) {
  v1::Case p;
  CaseToProto(c, &p);
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string json;
  // printing a well-formed message cannot fail; a non-finite double prints as "NaN"/"Infinity"
  (void)google::protobuf::util::MessageToJsonString(p, &json, options);
  return json;
}

}  // namespace mudcrack
