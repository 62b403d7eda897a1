// ModelParamsFromCase: the one place where a case's lab units (mm, h, %, kPa, µm) become the Model's
// SI parameters shared by every scene.
#include <algorithm>
#include <cmath>
#include <string>

#include "mudcrack/case_fields.h"
#include "mudcrack/contact_law.h"
#include "mudcrack/hydraulic_law.h"
#include "mudcrack/relaxation_method.h"
#include "scenes/scenes.h"
#include "util/text.h"

namespace mudcrack {

namespace {

constexpr double kSecondsPerHour = 3600.0;

// A registered contact law of the kind the field needs (a bond law for bond.law, a law for unbonded
// pairs for contact.law) into *out, else InvalidArgument naming the field and the laws it may name.
Status ResolveContactLaw(const std::string& field, const std::string& name, bool bonded, const ContactLaw** out) {
  const ContactLaw* law = FindContactLaw(name);
  if (law == nullptr || law->bonded() != bonded)
    return Status::InvalidArgument(field + ": \"" + name + "\" is not a registered " +
                                   (bonded ? "bond law" : "law for unbonded pairs") + " (" +
                                   QuotedList(FindCaseField(field)->names()) + ")");
  *out = law;
  return Status::Ok();
}

Table ToTable(const CaseTable& t, double x_scale, double y_scale) {
  Table out;
  out.x.reserve(t.x.size());
  out.y.reserve(t.y.size());
  for (double v : t.x) out.x.push_back(v * x_scale);
  for (double v : t.y) out.y.push_back(v * y_scale);
  return out;
}

}  // namespace

// FidelityKnobsOf (declared in mudcrack/case.h), and why its multipliers. In the sr1/sc1 studies a
// coarser threshold is what costs accuracy, even with the breaks stamped along the ramp: between
// updates the mechanical state lags the water (2× the presets' threshold split sr1's upper half
// 12–16 pp early, docs/speed-vs-error.md "Along the ramp"). The quick ramp kept micro-cracks and the
// first macro-crack at the default's errors but suppressed sr1's late curling (0.04 mm at 40 h against
// 1.5–2.4 mm with the default's rate, resolution 0.35). With the FIRE restart (relaxation.cpp) quick's
// threshold, tolerance, cap and water step could move further: at the paper's size sr1's first
// macro-crack came 0.5 pp from the reference's after 13 325 DEM steps (about 2 minutes on 2 threads),
// where the ramp alone took 28 490 steps and was 1.7 pp off ("A `quick` of about 2 minutes").
// "reference" lifts the step cap 20× (the presets' 1000 steps to 20 000), so that its relaxations end
// on the tolerance, not the cap.
FidelityKnobs FidelityKnobsOf(Fidelity fidelity) {
  FidelityKnobs k;
  if (fidelity == Fidelity::kQuick) {
    k.radius_threshold = 1.5;
    k.radius_ramp_steps = 0.25;
    k.relax_tolerance = 3.0;
    k.relax_max_steps = 0.5;
    k.hydraulic_max_step = 2.0;
    k.fire_restart_steps = 20;
  } else if (fidelity == Fidelity::kReference) {
    k.radius_threshold = 0.25;
    k.radius_ramp_steps = 0.25;
    k.relax_tolerance = 0.1;
    k.relax_max_steps = 20.0;
    k.explicit_hydraulics = true;
  }
  return k;
}

FidelityKnobs FidelityKnobsOf(const std::string& fidelity) {
  Fidelity f = Fidelity::kDefault;
  ParseOption(kFidelityNames, fidelity, &f);  // an unknown name changes nothing (validation refuses it)
  return FidelityKnobsOf(f);
}

int64_t ScaledRelaxMaxSteps(int64_t case_cap, const FidelityKnobs& k) {
  return std::max<int64_t>(1, std::llround(static_cast<double>(case_cap) * k.relax_max_steps));
}

Status ModelParamsFromCase(const CaseSpec& c, Model* m) {
  m->scene = c.scene;
  m->dimension = c.geometry.dimension;
  if (!ParseOption(kMouldNames, c.geometry.mould, &m->mould))
    return Status::InvalidArgument("geometry.mould: unknown mould \"" + c.geometry.mould + "\"");
  if (!ParseOption(kFidelityNames, c.fidelity, &m->fidelity))
    return Status::InvalidArgument("fidelity: unknown fidelity \"" + c.fidelity + "\"");
  m->run_hydraulics = c.coupling.hydraulics;
  m->run_mechanics = c.coupling.mechanics;
  m->source = c;

  SoilParams& soil = m->soil;
  soil.w0 = c.soil.w0_pct / 100.0;
  soil.specific_gravity = c.soil.specific_gravity;
  soil.water_density = c.soil.water_density;
  soil.shrinkage_coefficient = c.soil.shrinkage_coefficient * 100.0;  // per % → per unit w
  soil.shrinkage_limit = c.soil.shrinkage_limit_pct / 100.0;

  if (Status st = ResolveContactLaw("bond.law", c.bond.law, true, &m->bond_law); !st.ok()) return st;
  if (Status st = ResolveContactLaw("contact.law", c.contact.law, false, &m->friction_law); !st.ok()) return st;

  HydraulicParams& hp = m->hydraulics;
  m->hydraulic_law = FindHydraulicLaw(c.hydraulics.law);
  if (m->hydraulic_law == nullptr) {
    std::string names;
    for (const HydraulicLawInfo& l : HydraulicLaws()) names += std::string(names.empty() ? "" : ", ") + "\"" + l.name + "\"";
    return Status::InvalidArgument("hydraulics.law: unknown law \"" + c.hydraulics.law + "\" (registered: " + names + ")");
  }
  hp.theta_s = c.hydraulics.theta_s;
  hp.theta_r = c.hydraulics.theta_r;
  if (Status st = AlphaPerMetre(c.hydraulics.alpha, c.hydraulics.alpha_unit, &hp.alpha_per_m); !st.ok()) return st;
  hp.n = c.hydraulics.n;
  hp.ks = c.hydraulics.ks_m_per_h / kSecondsPerHour;
  hp.constant_diffusivity = c.hydraulics.constant_diffusivity_mm2_per_h * 1e-6 / kSecondsPerHour;
  hp.saturation_guard = c.hydraulics.saturation_guard;
  hp.fourier_number = c.hydraulics.fourier_number;
  hp.max_step = c.hydraulics.max_step_s;
  if (!ParseOption(kHydraulicSchemeNames, c.hydraulics.scheme, &hp.scheme))
    return Status::InvalidArgument("hydraulics.scheme: unknown scheme \"" + c.hydraulics.scheme + "\"");

  const double mean_radius = 0.5 * (c.geometry.r_min_mm + c.geometry.r_max_mm) * 1e-3 * RadiusScale(c);
  EvaporationParams& ev = m->evaporation;
  ev.enabled = c.evaporation.enabled;
  ev.rate = ToTable(c.evaporation.rate_mm_per_h, kSecondsPerHour, 1e-3 / kSecondsPerHour);
  ev.crack_flux_factor = c.evaporation.crack_flux_factor;
  ev.crack_open_gap = c.evaporation.crack_open_gap * mean_radius;

  BondParams& bp = m->bond;
  bp.young_modulus = ToTable(c.bond.young_modulus_kpa, 0.01, 1e3);
  bp.tensile_strength = ToTable(c.bond.tensile_strength_kpa, 0.01, 1e3);
  bp.softening = ToTable(c.bond.softening_um, 0.01, 1e-6);
  bp.stiffness_ratio = c.bond.stiffness_ratio;
  bp.tan_friction = c.bond.tan_friction;
  bp.tan_dilatancy = c.bond.tan_dilatancy;
  bp.break_damage = c.bond.break_damage;
  bp.mould_stiffness_factor = c.bond.mould_stiffness_factor;
  bp.mould_strength_factor = c.bond.mould_strength_factor;
  bp.mould_softening_factor = c.bond.mould_softening_factor;
  bp.yield_tolerance = c.bond.yield_tolerance;

  FrictionParams& fp = m->friction;
  fp.normal_stiffness_factor = c.contact.normal_stiffness_factor;
  fp.stiffness_ratio = c.contact.stiffness_ratio;
  fp.friction = c.contact.friction;
  fp.mould_friction = c.contact.mould_friction;

  MotionParams& mp = m->motion;
  mp.local_damping = c.motion.local_damping;
  mp.gravity = Vec3(0.0, 0.0, -c.motion.gravity_m_per_s2);
  mp.safety_factor = c.motion.safety_factor;
  if (!UseRelaxationMethod(c.motion.relaxation, &mp)) {
    std::string names;
    for (const RelaxationMethod& r : RelaxationMethods()) names += std::string(names.empty() ? "" : ", ") + "\"" + r.name + "\"";
    return Status::InvalidArgument("motion.relaxation: unknown method \"" + c.motion.relaxation + "\" (registered: " + names + ")");
  }
  mp.fire_max_step = c.motion.fire_max_step;
  m->particle_density = c.motion.density;

  // fidelity bundles the coupling knobs as multipliers on the case's values, and the FIRE restart where
  // the case sets none (FidelityKnobsOf above)
  const FidelityKnobs fk = FidelityKnobsOf(m->fidelity);
  mp.relax_tolerance = c.motion.relax_tolerance * fk.relax_tolerance;
  mp.relax_max_steps = ScaledRelaxMaxSteps(c.motion.relax_max_steps, fk);
  mp.fire_restart_steps = c.motion.fire_restart_steps > 0 ? c.motion.fire_restart_steps : fk.fire_restart_steps;
  m->hydraulics.max_step *= fk.hydraulic_max_step;
  if (fk.explicit_hydraulics) m->hydraulics.scheme = HydraulicScheme::kExplicit;

  CouplingParams& cp = m->coupling;
  cp.radius_threshold = c.coupling.radius_threshold * fk.radius_threshold;
  cp.radius_ramp_steps = std::llround(static_cast<double>(c.coupling.radius_ramp_steps) * fk.radius_ramp_steps);
  cp.end_time = c.stop.end_time_h * kSecondsPerHour;
  cp.end_w = c.stop.end_w_pct / 100.0;
  cp.max_wall = c.stop.max_wall_s;
  cp.sample_every = c.output.sample_every_h * kSecondsPerHour;

  // what the stages once read from Model::source: the mechanical loops' threads, the loading scenes'
  // water content and stop
  m->threads = c.threads;
  m->loading.water_content = c.loading.water_content_pct / 100.0;
  m->loading.max_displacement = c.loading.max_displacement_mm * 1e-3;
  return Status::Ok();
}

Status StartLoadingScene(const CaseSpec& c, const char* scene, Model* m, State* s) {
  *m = Model();
  *s = State();
  if (Status st = ModelParamsFromCase(c, m); !st.ok()) return st;
  m->scene = scene;
  m->run_hydraulics = false;
  m->run_mechanics = true;
  if (m->bond.young_modulus.empty() || m->bond.tensile_strength.empty() || m->bond.softening.empty())
    return Status::InvalidArgument("bond: young_modulus_kpa, tensile_strength_kpa and softening_um tables are required");
  return Status::Ok();
}

}  // namespace mudcrack
