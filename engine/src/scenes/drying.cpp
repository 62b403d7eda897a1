// BuildDryingScene and the drying presets: a clay slurry layer in a rectangular or circular mould,
// bonded, with a fixed particle layer for the mould's base and walls (the paper's §3.3 samples).
//
// Scene: a dense random packing (sample/packing.h) of radii in [r_min, r_max] ÷ resolution fills the
// mould interior; soil particles (centre inside) carry water, the boundary layer is fixed. Every pair
// closer than bond.bond_gap_tolerance mean radii is bonded (soil–soil and soil–boundary); when
// bond.mould_strength_factor is 0 (a greased mould) the soil–boundary pairs get no bond at all, and with
// contact.mould_friction = 0 the soil then slides freely on the mould. Equivalent continuum volumes are
// the spheres' volumes scaled so that they sum to the mould interior's volume (docs/model.md §2), solids
// those of a saturated slurry at w0, A_ss0 the mould's plan area. 2D scenes (x–z discs) are slices of
// unit thickness (1 m) through the same mould.
//
// Presets (parameters: docs/parameters.md):
//  * sr1, sr2: rectangular 251 × 25 × 12.4 mm, w0 159.6 / 160.7 %, the rectangular E(t) (docs/parameters.md §2).
//  * sc1, sc2: circular Ø140 × 5 mm, w0 156.7 / 158.3 %, the circular E(t).
//    sr2 and sc2 take their twin's E(t) unchanged: the paper gives w(t) for SR1 and SC1 only, and the
//    E(t) tables are fitted to those. Their rooms were more humid (Table 2: SR2 35.6–64.3 % RH against
//    SR1's 29.3–42.5 %, SC2 34.8–47.9 % against SC1's 27.5–36.6 %, all at about 22 °C), so by Dalton's
//    law (E ∝ 1 − RH at one temperature) they probably dried about 22 % (SR2) and 14 % (SC2) slower;
//    that is not applied. The snapshot water contents are the twins' (the paper's figures).
//  * free-shrink: the greased circular mould (no soil–mould bond, no mould friction), w0 155.3 %.
//  * demo: a small, coarse, fast-drying rectangular strip that cracks within a minute on 2 cores.
// Bond tables E*(w), σt(w), u0(w): docs/parameters.md §3.3 (estimates, the paper's Fig. 9 is not published).
// E(t) tables: fitted so that the integrated mean w passes exactly through the paper's (t, w) pairs
// (rectangular, SR1: 149.4 % at 3.7 h, 143.6 % at 5.8 h, 100.7 % at 20 h, 41.5 % at 46.1 h, 18.9 % at
// the end; circular, SC1: 135 % at 3.4 h, 47 % at 20 h, 15.1 % final), checked by
// tests/engine/scenes/drying_test.cpp. They prescribe the evaporation; whether the model can deliver it
// is the shortfall's business.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sample/bond_disorder.h"
#include "sample/packing.h"
#include "scenes/scenes.h"
#include "step/hydraulics.h"
#include "step/mechanics.h"
#include "step/surfaces.h"

namespace mudcrack {

Status BuildDryingScene(const CaseSpec& c, Model* m, State* s) {
  *m = Model();
  *s = State();
  if (Status st = ModelParamsFromCase(c, m); !st.ok()) return st;
  m->scene = "drying";

  const GeometrySpec& g = c.geometry;
  const bool circular = m->mould == Mould::kCircular;
  const bool flat = g.dimension == 2;
  PackingSpec spec;
  spec.shape = circular ? MouldShape::kCylinder : MouldShape::kBox;
  spec.dimension = g.dimension;
  spec.length = g.length_mm * 1e-3;
  spec.width = g.width_mm * 1e-3;
  spec.diameter = g.diameter_mm * 1e-3;
  spec.height = g.height_mm * 1e-3;
  spec.r_min = g.r_min_mm * 1e-3 * RadiusScale(c);
  spec.r_max = g.r_max_mm * 1e-3 * RadiusScale(c);
  spec.boundary_layers = g.boundary_layers;
  spec.base = spec.walls = true;
  spec.seed = c.seed;
  spec.threads = c.threads;
  Packing p;
  if (Status st = GenerateOrLoadPacking(spec, &p); !st.ok()) return st;
  if (p.n_soil == 0) return Status::InvalidArgument("geometry: the mould holds no soil particle at this resolution");

  m->n_particles = p.size();
  m->n_soil = p.n_soil;
  m->position0 = p.position;
  m->radius0 = p.radius;
  m->prescribed_velocity.clear();  // the mould is fixed: the integration skips its particles
  m->box_lo = p.box_lo;
  m->box_hi = p.box_hi;

  // plan area (A_ss0) and volume of the mould interior; 2D: a slice 1 m thick
  const double span = circular ? spec.diameter : spec.length;
  double plan = flat ? span * 1.0 : (circular ? 0.25 * std::numbers::pi * spec.diameter * spec.diameter : spec.length * spec.width);
  m->evaporation.top_area0 = plan;
  const double sample_volume = plan * spec.height;

  // equivalent volumes: particle volumes scaled to the sample's; solids of a saturated slurry at w0
  double sum = 0.0;
  std::vector<double> own(m->n_soil);
  for (int32_t i = 0; i < m->n_soil; ++i) {
    const double r = p.radius[i];
    own[i] = flat ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
    sum += own[i];
  }
  const double e0 = m->soil.w0 * m->soil.specific_gravity;
  const double n0 = e0 / (1.0 + e0);
  m->volume0.resize(m->n_soil);
  m->solid_volume.resize(m->n_soil);
  for (int32_t i = 0; i < m->n_soil; ++i) {
    m->volume0[i] = own[i] * sample_volume / sum;
    m->solid_volume[i] = (1.0 - n0) * m->volume0[i];
  }

  // bonds; a greased mould (zero soil–mould strength) has none to the mould
  BondPairs pairs;
  FindBondPairs(p, c.bond.bond_gap_tolerance, &pairs);
  const bool greased = c.bond.mould_strength_factor == 0.0;
  for (size_t k = 0; k < pairs.i.size(); ++k) {
    if (greased && pairs.type[k] == BondType::kSoilBoundary) continue;
    m->bond_i.push_back(pairs.i[k]);
    m->bond_j.push_back(pairs.j[k]);
    m->bond_type.push_back(pairs.type[k]);
  }

  AssignBondStrengthDisorder(c, m);
  *s = MakeState(*m);
  InitHydraulics(*m, *s);
  InitMechanics(*m, *s);
  FindSurfaces(*m, *s);
  return Status::Ok();
}

namespace {

// The speed knobs the speed-vs-error studies recommend (docs/speed-vs-error.md): relax with FIRE on
// density-scaled masses, with steps up to 1.3 critical steps, after every 1.6 % of radius change, moving
// the radii over the first 400 DEM steps, to an unbalanced-force ratio of 1e-2. The scaled masses took
// 2.7× fewer DEM steps than plain FIRE for the same errors in the sr1 study; the ramp removes the
// step-load overshoot that made coarse updates crack too much, so that 4× coarser updates than before
// (0.4 %, applied at once) are cheaper and closer to the finest runs (docs/speed-vs-error.md, "Radius
// ramps"). With the ramp FIRE's larger step is free too (12–17 % fewer steps, errors unchanged; without
// it the overshoot moved sc1's first macro-crack by 2 pp). The water takes implicit steps of max_step_s
// (60 s) instead of the explicit Eq. 40 step (≈ 0.4 s near saturation at the paper's particle size):
// 13× cheaper hydraulics, w_top within 0.1 pp after 2 h (sr1 study). Each relaxation gets at most 1000
// DEM steps: what a relaxation has not settled by then carries into the next update's, and the late
// tails (contacts closing and sliding, up to ~3000 steps) cost most of a run but hardly move its counts
// (sr1 at resolution 0.5 to 47 h, two packings: 2.4× fewer steps, micro-cracks within 5 %, the same
// block count at 47 h; at the paper's size the first macro-crack 111.5 % against 111.4 % uncapped;
// docs/speed-vs-error.md, "Capped relaxations", also for where that quantity is fragile).
void SetRecommendedSpeedKnobs(CaseSpec* c) {
  c->hydraulics.scheme = "implicit";
  c->motion.relaxation = "fire-scaled";
  c->motion.fire_max_step = 1.3;
  c->coupling.radius_threshold = 1.6e-2;
  c->coupling.radius_ramp_steps = 400;
  c->motion.relax_tolerance = 1e-2;
  c->motion.relax_max_steps = 1000;
}

CaseSpec Rectangular(const char* name, double w0_pct) {
  CaseSpec c;
  c.preset = name;
  c.scene = "drying";
  c.geometry.mould = "rectangular";
  c.geometry.length_mm = 251.0;
  c.geometry.width_mm = 25.0;
  c.geometry.height_mm = 12.4;
  c.soil.w0_pct = w0_pct;
  SetWerribeeClayBonds(&c);
  // fitted to the paper's rectangular (t, w) pairs (docs/parameters.md §2) to 46.1 h; then down to 0.05 mm/h at
  // 60 h and held there (docs/parameters.md §2's proposed late rate), until the mean w reaches the paper's late-stage
  // 18.9 %. The held rate is a demand: once the top has dried to residual the soil delivers less
  // (recorded as the shortfall). A table that fell to zero at 87.3 h, its integral ending at 18.9 %,
  // left the paper's size at 24.95 % (2.4 g short); with the held demand resolution 0.5 reaches 20 %
  // at 88.5 h and 18.9 % at 94.1 h, with w(t) unchanged to 46.1 h (docs/validation.md)
  c.evaporation.rate_mm_per_h = {{0, 5.8, 10, 20, 30, 46.1, 60}, {0.17314, 0.17379, 0.195, 0.18964, 0.17, 0.06906, 0.05}};
  // the water contents of the paper's SR1 snapshots (its Figs. 14–18)
  c.output.snapshot_w_pct = {133.9, 124.2, 117.6, 100.7, 96.5, 41.5, 18.9};
  c.output.crack_map_w_pct = {133.9, 124.2, 117.6, 100.7, 96.5, 41.5, 18.9};
  c.stop.end_w_pct = 18.9;
  c.stop.end_time_h = 150.0;  // a bound, should the delivered flux stall
  return c;
}

CaseSpec Circular(const char* name, double w0_pct) {
  CaseSpec c;
  c.preset = name;
  c.scene = "drying";
  c.geometry.mould = "circular";
  c.geometry.diameter_mm = 140.0;
  c.geometry.length_mm = 140.0;
  c.geometry.width_mm = 140.0;
  c.geometry.height_mm = 5.0;
  c.soil.w0_pct = w0_pct;
  SetWerribeeClayBonds(&c);
  // fitted to the paper's circular (t, w) pairs (docs/parameters.md §2): 135 % at 3.4 h, 47 % at 20 h, 15.1 % final
  c.evaporation.rate_mm_per_h = {{0, 8, 20, 38.8}, {0.16424, 0.16424, 0.08727, 0.0}};
  // the water contents of the paper's SC1 snapshots (its Figs. 20–23)
  c.output.snapshot_w_pct = {128.2, 126.8, 115.3, 71.6, 47.0, 15.1};
  c.output.crack_map_w_pct = {128.2, 126.8, 115.3, 71.6, 47.0, 15.1};
  c.stop.end_time_h = 40.0;
  return c;
}

CaseSpec Demo() {
  // A strip 40 × 8 × 4 mm of ~1.1 mm particles (resolution 0.8: radii 0.56–0.88 mm; ~500 soil and
  // ~500 mould particles), drying at 3 mm/h (17× the experiment) with the estimated Werribee tables
  // (docs/parameters.md §3.3; the demo is a showcase, not a validation, and keeps them) except:
  // bonds 3× more brittle (u0 × 0.3), so that damage localises into a crack in a sample this short,
  // and soil–mould bonds as strong as soil–soil ones (mould_strength_factor 1), so that the base still
  // restrains the strip after the first soil–mould bonds let go (with the paper's 0.5 a 40 mm strip
  // detaches whole and never splits). Speed knobs: update every 0.4 % of radius change, tolerance
  // 1e-2, but the paper's local damping rather than FIRE: with FIRE the first soil–soil breaks (top
  // surface, w ≈ 156 %) land in the same relaxation as the first soil–boundary ones, and the demo is
  // meant to show detachment first. One thread (a thousand particles do not feed two). It stops at
  // w = 120 %, past the first macro-crack (~135 %).
  CaseSpec c = Rectangular("demo", 159.6);
  c.geometry.length_mm = 40.0;
  c.geometry.width_mm = 8.0;
  c.geometry.height_mm = 4.0;
  c.resolution = 0.8;
  c.threads = 1;
  SetEstimatedWerribeeClayBonds(&c);
  for (double& u0 : c.bond.softening_um.y) u0 *= 0.3;
  c.bond.mould_strength_factor = 1.0;
  c.evaporation.rate_mm_per_h = {{0.0}, {3.0}};
  c.coupling.radius_threshold = 4e-3;
  c.motion.relax_tolerance = 1e-2;
  c.output.snapshot_w_pct = {150.0, 140.0, 130.0, 120.0};
  c.output.crack_map_w_pct = {140.0, 130.0, 120.0};
  c.output.sample_every_h = 0.02;
  c.stop.end_time_h = 1.0;
  c.stop.end_w_pct = 120.0;
  return c;
}

// A paper sample with the recommended speed knobs.
CaseSpec WithSpeedKnobs(CaseSpec c) {
  SetRecommendedSpeedKnobs(&c);
  return c;
}

}  // namespace

CaseSpec Sr1Preset() { return WithSpeedKnobs(Rectangular("sr1", 159.6)); }
CaseSpec Sr2Preset() { return WithSpeedKnobs(Rectangular("sr2", 160.7)); }
CaseSpec Sc1Preset() { return WithSpeedKnobs(Circular("sc1", 156.7)); }
CaseSpec Sc2Preset() { return WithSpeedKnobs(Circular("sc2", 158.3)); }

CaseSpec FreeShrinkPreset() {
  // the case's fine speed knobs: the free-shrinkage check (strain = α_sh Δw within 2 %) needs the
  // mechanics to follow the radii closely
  CaseSpec c = Circular("free-shrink", 155.3);
  c.bond.mould_strength_factor = 0.0;  // greased: no soil–mould bond …
  c.contact.mould_friction = 0.0;      // … and no friction against the mould
  return c;
}

CaseSpec DemoPreset() { return Demo(); }

}  // namespace mudcrack
