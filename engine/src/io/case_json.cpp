// CaseToJsonObject: every CaseSpec field by its proto name (see case_json.h).
#include "io/case_json.h"

namespace mudcrack {
namespace {

nlohmann::ordered_json TableJson(const CaseTable& t) { return {{"x", t.x}, {"y", t.y}}; }

}  // namespace

nlohmann::ordered_json CaseToJsonObject(const CaseSpec& c) {
  nlohmann::ordered_json j;
  j["preset"] = c.preset;
  j["scene"] = c.scene;
  j["fidelity"] = c.fidelity;
  j["resolution"] = c.resolution;
  j["seed"] = c.seed;
  j["threads"] = c.threads;
  const GeometrySpec& g = c.geometry;
  j["geometry"] = {{"mould", g.mould},         {"length_mm", g.length_mm},   {"width_mm", g.width_mm},
                   {"diameter_mm", g.diameter_mm}, {"height_mm", g.height_mm}, {"r_min_mm", g.r_min_mm},
                   {"r_max_mm", g.r_max_mm},   {"dimension", g.dimension},   {"boundary_layers", g.boundary_layers}};
  const SoilSpec& s = c.soil;
  j["soil"] = {{"w0_pct", s.w0_pct},
               {"specific_gravity", s.specific_gravity},
               {"water_density", s.water_density},
               {"shrinkage_coefficient", s.shrinkage_coefficient},
               {"shrinkage_limit_pct", s.shrinkage_limit_pct}};
  const HydraulicsSpec& h = c.hydraulics;
  j["hydraulics"] = {{"law", h.law},
                     {"theta_s", h.theta_s},
                     {"theta_r", h.theta_r},
                     {"alpha", h.alpha},
                     {"alpha_unit", h.alpha_unit},
                     {"n", h.n},
                     {"ks_m_per_h", h.ks_m_per_h},
                     {"constant_diffusivity_mm2_per_h", h.constant_diffusivity_mm2_per_h},
                     {"saturation_guard", h.saturation_guard},
                     {"fourier_number", h.fourier_number},
                     {"max_step_s", h.max_step_s},
                     {"scheme", h.scheme}};
  const EvaporationSpec& e = c.evaporation;
  j["evaporation"] = {{"rate_mm_per_h", TableJson(e.rate_mm_per_h)},
                      {"crack_flux_factor", e.crack_flux_factor},
                      {"crack_open_gap", e.crack_open_gap},
                      {"enabled", e.enabled}};
  const BondSpec& b = c.bond;
  j["bond"] = {{"law", b.law},
               {"young_modulus_kpa", TableJson(b.young_modulus_kpa)},
               {"tensile_strength_kpa", TableJson(b.tensile_strength_kpa)},
               {"softening_um", TableJson(b.softening_um)},
               {"stiffness_ratio", b.stiffness_ratio},
               {"tan_friction", b.tan_friction},
               {"tan_dilatancy", b.tan_dilatancy},
               {"break_damage", b.break_damage},
               {"mould_stiffness_factor", b.mould_stiffness_factor},
               {"mould_strength_factor", b.mould_strength_factor},
               {"mould_softening_factor", b.mould_softening_factor},
               {"bond_gap_tolerance", b.bond_gap_tolerance},
               {"yield_tolerance", b.yield_tolerance}};
  const ContactSpec& k = c.contact;
  j["contact"] = {{"law", k.law},
                  {"normal_stiffness_factor", k.normal_stiffness_factor},
                  {"stiffness_ratio", k.stiffness_ratio},
                  {"friction", k.friction},
                  {"mould_friction", k.mould_friction}};
  const MotionSpec& mo = c.motion;
  j["motion"] = {{"local_damping", mo.local_damping},     {"gravity_m_per_s2", mo.gravity_m_per_s2},
                 {"safety_factor", mo.safety_factor},     {"relaxation", mo.relaxation},
                 {"relax_tolerance", mo.relax_tolerance}, {"relax_max_steps", mo.relax_max_steps},
                 {"density", mo.density},                 {"fire_max_step", mo.fire_max_step},
                 {"fire_restart_steps", mo.fire_restart_steps}};
  const CouplingSpec& cp = c.coupling;
  j["coupling"] = {
      {"radius_threshold", cp.radius_threshold}, {"radius_ramp_steps", cp.radius_ramp_steps},
      {"hydraulics", cp.hydraulics},             {"mechanics", cp.mechanics}};
  const LoadingSpec& l = c.loading;
  j["loading"] = {{"rate_mm_per_s", l.rate_mm_per_s},
                  {"max_displacement_mm", l.max_displacement_mm},
                  {"water_content_pct", l.water_content_pct},
                  {"notch_mm", l.notch_mm},
                  {"span_mm", l.span_mm}};
  const OutputSpec& o = c.output;
  j["output"] = {{"sample_every_h", o.sample_every_h}, {"snapshot_w_pct", o.snapshot_w_pct},
                 {"crack_map_w_pct", o.crack_map_w_pct}, {"hdf5", o.hdf5},
                 {"png", o.png},                        {"checkpoint_every_s", o.checkpoint_every_s}};
  const StopSpec& st = c.stop;
  j["stop"] = {{"end_time_h", st.end_time_h}, {"end_w_pct", st.end_w_pct}, {"max_wall_s", st.max_wall_s}};
  return j;
}

}  // namespace mudcrack
