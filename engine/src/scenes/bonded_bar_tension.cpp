// BuildBondedBarTensionScene and its preset: a bonded prism pulled apart by its end grips, for the
// stress–strain curve, the assembly's effective Young's modulus and its tensile strength as functions
// of the contact parameters. Mechanics only.
//
// Geometry (x along the bar): a dense random packing filling [0, length] × [0, width] × [0, height]
// (geometry.length_mm/width_mm/height_mm; 2D: an x–z slice of discs 1 m thick), radii [r_min, r_max] ÷
// resolution (scenes.h RadiusScale: resolution 1 = the paper's 0.45–0.70 mm). Every pair within
// bond.bond_gap_tolerance is bonded. The grips are the particles whose centre lies within 2 r_max of
// either end: they become boundary particles moving at ∓rate/2 along x, so the grips separate at
// loading.rate_mm_per_s. The grip bonds belong to the specimen: they are typed soil–soil (no soil–mould
// factors), so the bar does not fail at an artificial weak layer. RunLoading reports the bar tension as
// Sample::load and the grip separation as Sample::displacement: stress = load / (width · height)
// (2D: height · 1 m), strain = displacement / length.
//
// Scaling (the tests' check): with E* fixed and σt, u0 scaled together by a, every bond's curve is
// self-similar (σ → aσ at u → a u) and so is the frictional contact law, so without gravity the
// assembly's strength scales by a; its modulus scales with E*. The preset switches gravity off.
#include <algorithm>
#include <cmath>
#include <vector>

#include "sample/bond_disorder.h"
#include "sample/packing.h"
#include "scenes/scenes.h"
#include "step/mechanics.h"

namespace mudcrack {

Status BuildBondedBarTensionScene(const CaseSpec& c, Model* m, State* s) {
  if (Status st = StartLoadingScene(c, "bonded-bar-tension", m, s); !st.ok()) return st;

  const GeometrySpec& g = c.geometry;
  PackingSpec spec;
  spec.shape = MouldShape::kBox;
  spec.dimension = g.dimension;
  spec.length = g.length_mm * 1e-3;
  spec.width = g.width_mm * 1e-3;
  spec.height = g.height_mm * 1e-3;
  spec.r_min = g.r_min_mm * 1e-3 * RadiusScale(c);
  spec.r_max = g.r_max_mm * 1e-3 * RadiusScale(c);
  spec.boundary_layers = 0.0;
  spec.base = spec.walls = false;
  spec.seed = c.seed;
  spec.threads = c.threads;
  if (!(spec.length > 8.0 * spec.r_max))
    return Status::InvalidArgument("geometry.length_mm must exceed 8 r_max ÷ resolution for the bar and its grips");
  Packing p;
  if (Status st = GenerateOrLoadPacking(spec, &p); !st.ok()) return st;

  const double grip = 2.0 * spec.r_max;
  std::vector<uint8_t> in_grip(p.size(), 0);
  for (int32_t i = 0; i < p.size(); ++i)
    in_grip[i] = p.position[i].x() < grip || p.position[i].x() > spec.length - grip;
  PartitionBoundaryLast(in_grip, &p);
  if (p.n_soil < 10) return Status::InvalidArgument("resolution: the bar has fewer than 10 particles between its grips");

  const double rate = c.loading.rate_mm_per_s * 1e-3;
  m->n_particles = p.size();
  m->n_soil = p.n_soil;
  m->position0 = p.position;
  m->radius0 = p.radius;
  m->prescribed_velocity.assign(m->n_particles, Vec3::Zero());
  for (int32_t i = p.n_soil; i < p.size(); ++i)
    m->prescribed_velocity[i] = Vec3(p.position[i].x() < 0.5 * spec.length ? -0.5 * rate : 0.5 * rate, 0, 0);
  m->box_lo = p.box_lo;
  m->box_hi = p.box_hi;
  BondPairs pairs;
  FindBondPairs(p, c.bond.bond_gap_tolerance, &pairs);
  m->bond_i = pairs.i;
  m->bond_j = pairs.j;
  m->bond_type.assign(pairs.i.size(), BondType::kSoilSoil);  // grips are part of the specimen
  AssignBondStrengthDisorder(c, m);
  *s = MakeState(*m);
  InitMechanics(*m, *s);
  return Status::Ok();
}

CaseSpec BondedBarTensionPreset() {
  CaseSpec c;
  c.preset = "bonded-bar-tension";
  c.scene = "bonded-bar-tension";
  SetWerribeeClaySpecimen(40.0, 10.0, 10.0, &c);
  c.loading.max_displacement_mm = 0.4;  // 1 % strain: past the peak
  c.motion.gravity_m_per_s2 = 0.0;      // keeps the response self-similar in (σt, u0)
  return c;
}

}  // namespace mudcrack
