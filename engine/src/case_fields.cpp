// The case field table (mudcrack/case_fields.h): one row per field of mudcrack.v1.Case, in proto order,
// with its unit, allowed values and meaning. The allowed values are deliberately generous (what is
// physically meaningful for a clay layer and numerically safe for the engine), not a calibration: a value
// inside them may still be a poor choice, a value outside them is refused. Rules that relate one field to
// another (r_max ≥ r_min, a ramp under the step cap, …) are in case_validation.cpp.
#include "mudcrack/case_fields.h"


#include "mudcrack/case_options.h"
#include "mudcrack/contact_law.h"
#include "mudcrack/hydraulic_law.h"
#include "mudcrack/relaxation_method.h"
#include "mudcrack/scene.h"
#include "util/text.h"

namespace mudcrack {
namespace {

// A row's path and where CaseSpec keeps it, from the member names, so the two cannot disagree.
#define MUDCRACK_TOP(name) #name, [](CaseSpec& c) -> FieldRef { return &c.name; }
#define MUDCRACK_IN(section, name) #section "." #name, [](CaseSpec& c) -> FieldRef { return &c.section.name; }

// A row under construction: CaseField with chained setters, so each row reads as one line of facts.
struct Row : CaseField {
  Row(std::string_view p, FieldRef (*r)(CaseSpec&)) {
    path = p;
    ref = r;
  }
  Row&& Unit(std::string_view u) && { unit = u; return std::move(*this); }
  Row&& In(Interval r) && { range = r; return std::move(*this); }
  Row&& InFor(Interval (*f)(const CaseSpec&)) && { range_for = f; return std::move(*this); }
  Row&& X(Interval r, std::string_view u) && { x_range = r; x_unit = u; return std::move(*this); }
  Row&& Required(bool (*f)(const CaseSpec&)) && { required = f; return std::move(*this); }
  Row&& Names(std::vector<std::string> (*f)(), std::string_view intro = "one of") && {
    names = f;
    names_intro = intro;
    return std::move(*this);
  }
  Row&& Hint(std::string_view h) && { hint = h; return std::move(*this); }
  Row&& EmptyAllowed() && { empty_allowed = true; return std::move(*this); }
  Row&& Unchecked() && { checked = false; return std::move(*this); }
  Row&& Doc(std::string_view d) && { description = d; return std::move(*this); }
};

std::vector<std::string> PresetNames() {
  std::vector<std::string> names;
  for (const PresetInfo& p : Presets()) names.emplace_back(p.name);
  return names;
}
std::vector<std::string> SceneNames() {
  std::vector<std::string> names;
  for (const SceneInfo& s : Scenes()) names.emplace_back(s.name);
  return names;
}
std::vector<std::string> HydraulicLawNames() {
  std::vector<std::string> names;
  for (const HydraulicLawInfo& l : HydraulicLaws()) names.emplace_back(l.name);
  return names;
}
// Registered contact laws of one kind: bond laws (bonded) or laws for unbonded and broken pairs.
template <bool kBonded>
std::vector<std::string> ContactLawNames() {
  std::vector<std::string> names;
  for (const ContactLawInfo& l : ContactLaws())
    if (l.instance()->bonded() == kBonded) names.emplace_back(l.name);
  return names;
}
std::vector<std::string> FidelityNames() { return OptionNames(kFidelityNames); }
std::vector<std::string> MouldNames() { return OptionNames(kMouldNames); }
std::vector<std::string> AlphaUnitNames() { return OptionNames(kAlphaUnitNames); }
std::vector<std::string> HydraulicSchemeNames() { return OptionNames(kHydraulicSchemeNames); }
std::vector<std::string> RelaxationNames() {
  std::vector<std::string> names;
  for (const RelaxationMethod& r : RelaxationMethods()) names.emplace_back(r.name);
  return names;
}

// A mould's own sizes must be positive; the other mould's sizes need only be harmless.
template <Mould kMould>
Interval SizeOf(const CaseSpec& c) {
  Mould m{};
  const bool own = ParseOption(kMouldNames, c.geometry.mould, &m) && m == kMould;
  return own ? Positive(10000.0) : Closed(0.0, 10000.0);
}
Interval Diffusivity(const CaseSpec& c) {
  return c.hydraulics.law == "constant" ? Positive(1e8) : Closed(0.0, 1e8);  // law "constant" needs D > 0
}
bool EvaporationTableRequired(const CaseSpec& c) { return c.evaporation.enabled && c.coupling.hydraulics; }
bool BondTablesRequired(const CaseSpec& c) { return c.coupling.mechanics; }

const Interval kSize = Positive(10000.0);
const Interval kWaterContent = Closed(0.0, 1000.0);

std::vector<CaseField> MakeTable() {
  std::vector<CaseField> t;
  auto add = [&t](Row&& r) { t.push_back(std::move(r)); };
  add(Row(MUDCRACK_TOP(preset)).Names(PresetNames, "empty or one of the presets").EmptyAllowed()
          .Doc("start from this preset; the fields a case file sets override it"));
  add(Row(MUDCRACK_TOP(scene)).Names(SceneNames, "a registered scene:").Doc("what is simulated"));
  add(Row(MUDCRACK_TOP(fidelity)).Names(FidelityNames).Doc("speed-knob bundle (docs/speed-vs-error.md)"));
  add(Row(MUDCRACK_TOP(resolution)).In(Closed(0.05, 100.0))
          .Doc("particle fineness: radii are the geometry's r_min/r_max divided by it "
               "(2: half-size particles, ~8× as many)"));
  add(Row(MUDCRACK_TOP(seed)).Unchecked().Doc("packing seed"));
  add(Row(MUDCRACK_TOP(threads)).In(Closed(0, 4096)).Doc("engine threads (0: all cores)"));

  add(Row(MUDCRACK_IN(geometry, mould)).Names(MouldNames).Doc("the mould's shape"));
  add(Row(MUDCRACK_IN(geometry, length_mm)).Unit("mm").InFor(SizeOf<Mould::kRectangular>)
          .Doc("rectangular mould: inner length along x (> 0 for a rectangular mould)"));
  add(Row(MUDCRACK_IN(geometry, width_mm)).Unit("mm").InFor(SizeOf<Mould::kRectangular>)
          .Doc("rectangular mould: inner width along y (> 0 for a rectangular mould)"));
  add(Row(MUDCRACK_IN(geometry, diameter_mm)).Unit("mm").InFor(SizeOf<Mould::kCircular>)
          .Doc("circular mould: inner diameter (> 0 for a circular mould)"));
  add(Row(MUDCRACK_IN(geometry, height_mm)).Unit("mm").In(kSize).Doc("soil layer thickness"));
  add(Row(MUDCRACK_IN(geometry, r_min_mm)).Unit("mm").In(Positive(100.0))
          .Doc("smallest particle radius at resolution 1"));
  add(Row(MUDCRACK_IN(geometry, r_max_mm)).Unit("mm").In(Positive(100.0))
          .Doc("largest particle radius at resolution 1 (r_min_mm to 5 × r_min_mm)"));
  add(Row(MUDCRACK_IN(geometry, dimension)).In(Closed(2, 3))
          .Doc("3: spheres; 2: discs in the x–z plane (a vertical slice)"));
  add(Row(MUDCRACK_IN(geometry, boundary_layers)).Unit("× r_max").In(Closed(0.5, 10.0))
          .Doc("thickness of the mould's particle layer"));

  add(Row(MUDCRACK_IN(soil, w0_pct)).Unit("%").In(Positive(1000.0)).Doc("initial gravimetric water content"));
  add(Row(MUDCRACK_IN(soil, specific_gravity)).In(Closed(1.0, 10.0)).Doc("Gs of the solids"));
  add(Row(MUDCRACK_IN(soil, water_density)).Unit("kg/m³").In(Closed(500.0, 2000.0)).Doc("ρw"));
  add(Row(MUDCRACK_IN(soil, shrinkage_coefficient)).Unit("1/%").In(Closed(0.0, 0.1))
          .Doc("α_sh: volumetric strain per percent of w lost (α_sh·(w0 − w_SL) < 0.95)"));
  add(Row(MUDCRACK_IN(soil, shrinkage_limit_pct)).Unit("%").In(kWaterContent)
          .Doc("w_SL: no shrinkage below it (≤ w0_pct)"));

  add(Row(MUDCRACK_IN(hydraulics, law)).Names(HydraulicLawNames, "a registered hydraulic law:")
          .Doc("water retention and conductivity law"));
  add(Row(MUDCRACK_IN(hydraulics, theta_s)).In(Positive(1.0)).Doc("saturated volumetric water content"));
  add(Row(MUDCRACK_IN(hydraulics, theta_r)).In(Closed(0.0, 1.0)).Doc("residual volumetric water content (< theta_s)"));
  add(Row(MUDCRACK_IN(hydraulics, alpha)).Unit("(in alpha_unit)").In(Positive(1e4)).Doc("van Genuchten α"));
  add(Row(MUDCRACK_IN(hydraulics, alpha_unit)).Names(AlphaUnitNames)
          .Doc("unit of alpha (1/m of water head, 1/kPa, 1/cm)"));
  add(Row(MUDCRACK_IN(hydraulics, n)).In(OpenBelow(1.0, 20.0)).Doc("van Genuchten n"));
  add(Row(MUDCRACK_IN(hydraulics, ks_m_per_h)).Unit("m/h").In(Positive(10.0))
          .Doc("saturated hydraulic conductivity Ks"));
  add(Row(MUDCRACK_IN(hydraulics, constant_diffusivity_mm2_per_h)).Unit("mm²/h").InFor(Diffusivity)
          .Doc("law \"constant\": the diffusivity D (> 0 for that law)"));
  add(Row(MUDCRACK_IN(hydraulics, saturation_guard)).In(Positive(0.5))
          .Doc("ε_sat: D is evaluated at min(Se, 1 − ε_sat)"));
  add(Row(MUDCRACK_IN(hydraulics, fourier_number)).In(Positive(1.0))
          .Doc("Fn of Eq. 40, the explicit step (unused by the implicit scheme)"));
  add(Row(MUDCRACK_IN(hydraulics, max_step_s)).Unit("s").In(Positive(86400.0))
          .Doc("upper bound on the hydraulic step"));
  add(Row(MUDCRACK_IN(hydraulics, scheme)).Names(HydraulicSchemeNames)
          .Doc("time integration: explicit (Eq. 40 step) or implicit (backward Euler, steps of max_step_s)"));

  add(Row(MUDCRACK_IN(evaporation, rate_mm_per_h)).Unit("mm/h").In(Closed(0.0, 100.0)).X(Closed(0.0, 1e6), "h")
          .Required(EvaporationTableRequired)
          .Doc("E(t) per unit initial top area (x: time; needed when evaporation and hydraulics are on)"));
  add(Row(MUDCRACK_IN(evaporation, crack_flux_factor)).In(Closed(0.0, 1.0)).Doc("E_cs / E_ss: crack-face flux factor"));
  add(Row(MUDCRACK_IN(evaporation, crack_open_gap)).Unit("mean radii").In(Closed(0.0, 10.0))
          .Doc("opening that exposes a crack face"));
  add(Row(MUDCRACK_IN(evaporation, enabled)).Unchecked().Doc("evaporate from the top and crack faces"));

  add(Row(MUDCRACK_IN(bond, law)).Names(ContactLawNames<true>, "a registered bond law:").Doc("registered bond law"));
  add(Row(MUDCRACK_IN(bond, young_modulus_kpa)).Unit("kPa").In(Positive(1e9)).X(kWaterContent, "%")
          .Required(BondTablesRequired).Doc("E*(w) (x: w)"));
  add(Row(MUDCRACK_IN(bond, tensile_strength_kpa)).Unit("kPa").In(Positive(1e7)).X(kWaterContent, "%")
          .Required(BondTablesRequired).Doc("σt0(w) = σs0(w) (x: w)"));
  add(Row(MUDCRACK_IN(bond, softening_um)).Unit("µm").In(Positive(1e5)).X(kWaterContent, "%")
          .Required(BondTablesRequired).Doc("u0n(w) = u0s(w) (x: w)"));
  add(Row(MUDCRACK_IN(bond, stiffness_ratio)).In(Positive(100.0)).Doc("k* = kn/ks"));
  // the yield surface needs tanφ ≤ σs0/σt0 = 1 and the potential tanψ ≤ 1 (docs/model.md §4)
  add(Row(MUDCRACK_IN(bond, tan_friction)).In(Closed(0.0, 1.0)).Hint("the yield surface needs tanφ ≤ σs0/σt0 = 1")
          .Doc("tanφ"));
  add(Row(MUDCRACK_IN(bond, tan_dilatancy)).In(Closed(0.0, 1.0)).Doc("tanψ"));
  add(Row(MUDCRACK_IN(bond, break_damage)).In(Open(0.0, 1.0)).Doc("D_break: damage at which a bond breaks"));
  add(Row(MUDCRACK_IN(bond, mould_stiffness_factor)).In(Positive(100.0)).Doc("soil–mould E* factor"));
  add(Row(MUDCRACK_IN(bond, mould_strength_factor)).In(Closed(0.0, 100.0))
          .Doc("soil–mould σt0, σs0 factor (0: a greased mould, no soil–mould bonds)"));
  add(Row(MUDCRACK_IN(bond, mould_softening_factor)).In(Positive(100.0)).Doc("soil–mould u0 factor"));
  add(Row(MUDCRACK_IN(bond, bond_gap_tolerance)).Unit("mean radii").In(Closed(0.0, 1.0))
          .Doc("pairs closer than this gap are bonded"));
  add(Row(MUDCRACK_IN(bond, yield_tolerance)).In(Positive(1e-2)).Doc("return-mapping tolerance on F, relative to c²"));
  // CoV 1 is the exponential distribution (Weibull shape 1); above it the weakest bonds pile up at zero
  add(Row(MUDCRACK_IN(bond, strength_cov)).In(Closed(0.0, 1.0))
          .Doc("bond-strength disorder: coefficient of variation of each bond's σt0, σs0 factor (Weibull, "
               "mean 1, drawn from `seed`; 0: every bond has the table's strength)"));

  add(Row(MUDCRACK_IN(contact, law)).Names(ContactLawNames<false>, "a registered law for unbonded pairs:")
          .Doc("registered law for unbonded and broken pairs"));
  add(Row(MUDCRACK_IN(contact, normal_stiffness_factor)).In(Positive(100.0))
          .Doc("kn = factor · E*(w)·A_c/(r_i + r_j) of the pair"));
  add(Row(MUDCRACK_IN(contact, stiffness_ratio)).In(Positive(100.0)).Doc("kn/ks"));
  add(Row(MUDCRACK_IN(contact, friction)).In(Closed(0.0, 10.0)).Doc("Coulomb μ, soil–soil"));
  add(Row(MUDCRACK_IN(contact, mould_friction)).In(Closed(0.0, 10.0)).Doc("μ against mould particles (0: greased)"));

  add(Row(MUDCRACK_IN(motion, local_damping)).In(OpenAbove(0.0, 1.0)).Doc("Cundall's local damping α"));
  add(Row(MUDCRACK_IN(motion, gravity_m_per_s2)).Unit("m/s²").In(Closed(0.0, 1000.0)).Doc("gravity along −z"));
  add(Row(MUDCRACK_IN(motion, safety_factor)).In(Positive(1.0)).Doc("Δt = safety · min √(m/k) (Eq. 41)"));
  add(Row(MUDCRACK_IN(motion, relaxation)).Names(RelaxationNames).Doc("how the DEM relaxes to equilibrium"));
  add(Row(MUDCRACK_IN(motion, relax_tolerance)).In(Open(0.0, 1.0))
          .Doc("unbalanced-force ratio against the fixed force scale that ends a relaxation"));
  add(Row(MUDCRACK_IN(motion, relax_max_steps)).In(Closed(1, 1e10)).Doc("step cap per relaxation"));
  add(Row(MUDCRACK_IN(motion, density)).Unit("kg/m³").In(Closed(1.0, 1e5))
          .Doc("bulk density of the slurry for inertia when not derived"));
  // above √2 critical steps the explicit step may exceed the stability limit 2/ω_max that the
  // Gershgorin bound ω_max² ≤ 2 k/m guarantees
  add(Row(MUDCRACK_IN(motion, fire_max_step)).Unit("critical steps").In(OpenBelow(0.0, 1.41))
          .Doc("FIRE's largest step, in critical steps √(m/k) of Eq. 41"));
  add(Row(MUDCRACK_IN(motion, fire_restart_steps)).In(Closed(0, 1e6))
          .Doc("FIRE: restart after this many steps past the ramp without a new minimum of the unbalanced ratio "
               "(0: only when the power turns negative)"));

  add(Row(MUDCRACK_IN(coupling, radius_threshold)).In(Positive(0.1)).Doc("max Δr/r between mechanical updates"));
  add(Row(MUDCRACK_IN(coupling, radius_ramp_steps)).In(Closed(0, 1e6))
          .Doc("DEM steps over which an update moves the radii to their new values (0: at once; below the step cap)"));
  add(Row(MUDCRACK_IN(coupling, hydraulics)).Unchecked().Doc("run the hydraulic stages"));
  add(Row(MUDCRACK_IN(coupling, mechanics)).Unchecked().Doc("run the mechanical stages (at least one of the two)"));

  add(Row(MUDCRACK_IN(loading, rate_mm_per_s)).Unit("mm/s").In(Positive(1000.0))
          .Doc("plate/grip speed (quasi-static pseudo-rate)"));
  add(Row(MUDCRACK_IN(loading, max_displacement_mm)).Unit("mm").In(kSize).Doc("stop after this travel"));
  add(Row(MUDCRACK_IN(loading, water_content_pct)).Unit("%").In(kWaterContent)
          .Doc("w at which the bond tables are evaluated"));
  add(Row(MUDCRACK_IN(loading, notch_mm)).Unit("mm").In(Closed(0.0, 10000.0))
          .Doc("three-point bending: notch depth (< geometry.height_mm)"));
  add(Row(MUDCRACK_IN(loading, span_mm)).Unit("mm").In(kSize)
          .Doc("three-point bending: support spacing (≤ geometry.length_mm)"));

  add(Row(MUDCRACK_IN(output, sample_every_h)).Unit("h").In(Positive(1e4)).Doc("time-series spacing"));
  add(Row(MUDCRACK_IN(output, snapshot_w_pct)).Unit("%").In(kWaterContent).Doc("HDF5 snapshots at these mean w"));
  add(Row(MUDCRACK_IN(output, crack_map_w_pct)).Unit("%").In(kWaterContent).Doc("top-view PNGs at these mean w"));
  add(Row(MUDCRACK_IN(output, hdf5)).Unchecked().Doc("write result.h5 and result.xmf"));
  add(Row(MUDCRACK_IN(output, png)).Unchecked().Doc("write the crack-map PNGs"));
  add(Row(MUDCRACK_IN(output, checkpoint_every_s)).Unit("s").In(Positive(1e7))
          .Doc("wall-clock spacing of checkpoints when a sink asks for them"));

  add(Row(MUDCRACK_IN(stop, end_time_h)).Unit("h").Hint("0: off").In(Closed(0.0, 1e5))
          .Doc("stop at this physical time"));
  add(Row(MUDCRACK_IN(stop, end_w_pct)).Unit("%").Hint("0: off").In(kWaterContent)
          .Doc("or when the mean w falls to this (below soil.w0_pct)"));
  add(Row(MUDCRACK_IN(stop, max_wall_s)).Unit("s").Hint("0: off").In(Closed(0.0, 1e8))
          .Doc("or after this much wall time"));
  return t;
}

#undef MUDCRACK_TOP
#undef MUDCRACK_IN

}  // namespace

std::string Interval::ToString() const {
  std::string s(lo_open ? "(" : "[");
  s.append(FormatNumber(lo)).append(", ").append(FormatNumber(hi)).append(hi_open ? ")" : "]");
  return s;
}

std::string UnitAndHint(const CaseField& f) {
  std::string u(f.unit);
  if (!f.hint.empty()) u.append(u.empty() ? "(" : " (").append(f.hint).append(")");
  return u;
}

const std::vector<CaseField>& CaseFields() {
  static const std::vector<CaseField> table = MakeTable();
  return table;
}

ConstFieldRef FieldOf(const CaseSpec& c, const CaseField& f) {
  // the row's accessor only takes the field's address, so reading through it leaves the case unchanged
  return std::visit([](auto* p) -> ConstFieldRef { return p; }, f.ref(const_cast<CaseSpec&>(c)));
}

const CaseField* FindCaseField(std::string_view path) {
  for (const CaseField& f : CaseFields())
    if (f.path == path) return &f;
  return nullptr;
}

}  // namespace mudcrack
