// The Werribee clay every preset starts from: SetEstimatedWerribeeClayBonds, the bond tables estimated
// from the literature (docs/parameters.md §3.3): w [%] → E* [kPa], σt0 = σs0 [kPa], u0 [µm];
// SetWerribeeClayBonds, those tables with the factors calibrated on SR1 (docs/calibration.md, "The SR1
// calibration"), what the drying presets use; and SetWerribeeClaySpecimen, what the mechanical test
// presets (bending, tension) share, on the estimated tables.
#include "scenes/scenes.h"

namespace mudcrack {

namespace {

// Point I1 of the SR1 scan with bond-strength disorder (docs/calibration.md, "Bond-strength disorder: the
// SR1 scan"; its case file docs/calibration/sr1-disorder-scan/i1.json): the contact strength table
// × 20.8 (mean over bonds), each bond's factor Weibull with CoV 0.8, the softening table × 3.75,
// soil–mould bonds at 0.25 of the soil–soil strength. E*(w) and every other factor keep their estimates.
constexpr double kCalibratedStrengthScale = 20.8;
constexpr double kCalibratedSofteningScale = 3.75;
constexpr double kCalibratedMouldStrengthFactor = 0.25;
constexpr double kCalibratedStrengthCov = 0.8;

}  // namespace

void SetWerribeeClayBonds(CaseSpec* c) {
  SetEstimatedWerribeeClayBonds(c);
  for (double& y : c->bond.tensile_strength_kpa.y) y *= kCalibratedStrengthScale;
  for (double& y : c->bond.softening_um.y) y *= kCalibratedSofteningScale;
  c->bond.mould_strength_factor = kCalibratedMouldStrengthFactor;
  c->bond.strength_cov = kCalibratedStrengthCov;
}

void SetEstimatedWerribeeClayBonds(CaseSpec* c) {
  const std::vector<double> w = {13, 21.3, 26, 40, 60, 80, 100, 120, 127, 140, 150, 160};
  c->bond.young_modulus_kpa = {w, {36200, 24800, 20000, 10600, 4250, 1710, 688, 277, 201, 111, 71, 45}};
  c->bond.tensile_strength_kpa = {w, {217, 149, 120, 63.4, 25.5, 10.3, 4.13, 1.66, 1.21, 0.67, 0.42, 0.27}};
  c->bond.softening_um = {w, {10, 10.7, 13, 20, 30, 40, 50, 60, 63.5, 70, 75, 80}};
  c->bond.strength_cov = 0.0;  // the estimates are for a uniform clay: no bond-strength disorder
}

void SetWerribeeClaySpecimen(double length_mm, double width_mm, double height_mm, CaseSpec* c) {
  c->geometry.mould = "rectangular";
  c->geometry.length_mm = length_mm;
  c->geometry.width_mm = width_mm;
  c->geometry.height_mm = height_mm;
  c->geometry.r_min_mm = 0.45;
  c->geometry.r_max_mm = 0.70;
  c->geometry.boundary_layers = 1.0;  // unused: a specimen has no mould
  // The estimated tables, not the calibrated ones: the SR1 calibration saw w from 160 % down to 117 %
  // only, and its strength factor (× 20.8) carried to 21.3 % would put the beam at many times the
  // strength docs/parameters.md §3.3 estimates, with no bending test to say otherwise (docs/calibration.md).
  SetEstimatedWerribeeClayBonds(c);   // evaluated at the specimen's water content
  c->coupling.hydraulics = false;
  c->coupling.mechanics = true;
  c->evaporation.enabled = false;
  c->loading.water_content_pct = 21.3;  // Amarasiri et al. (2011)
  // pseudo-rate: ~1e-8 m of plate or grip travel per step at resolution 1 (dt ≈ 8e-7 s), ~1e-4 of the
  // wave speed
  c->loading.rate_mm_per_s = 12.5;
  // bulk density of the saturated clay at w = 21.3 %: Gs ρw (1 + w) / (1 + w Gs) ≈ 2060 kg/m³
  c->motion.density = 2060.0;
  c->output.png = false;
  c->stop.end_time_h = 1.0;
}

}  // namespace mudcrack
