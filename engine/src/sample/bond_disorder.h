// Bond-strength disorder: each initial bond's factor on the strength tables σt0(w) = σs0(w), drawn once
// per model from a Weibull distribution of mean 1 and a chosen coefficient of variation (bond.strength_cov),
// seeded from the packing seed, so that a bond's strength is a property of the packing like its position.
//
// Why Weibull: the weakest-link distribution of brittle strength; the clay aggregates' contacts differ in
// area, mineral bridges and flaws, and a homogeneous bond table makes the first bond to break the most
// stressed one, from which the crack runs at once (docs/calibration.md, "Bond-strength disorder").
#ifndef MUDCRACK_SAMPLE_BOND_DISORDER_H_
#define MUDCRACK_SAMPLE_BOND_DISORDER_H_

#include <cstdint>
#include <vector>

namespace mudcrack {

struct CaseSpec;
struct Model;

// The coefficient of variation of a Weibull distribution of shape (modulus) k: √(Γ(1+2/k)/Γ(1+1/k)² − 1).
double WeibullCov(double shape);

// The Weibull shape whose coefficient of variation is `cov` (0 < cov ≤ 1; cov = 1 is the exponential,
// shape 1), by bisection of the monotone WeibullCov to a relative 1e-12 in the shape.
double WeibullShapeForCov(double cov);

// `n` factors of mean 1 and coefficient of variation `cov` (> 0), Weibull by inversion of its CDF, from
// SplitMix64 seeded with `seed` mixed with a stream constant of its own (independent of the packing's).
std::vector<float> DrawBondStrengthFactors(double cov, uint64_t seed, int32_t n);

// Sets m->bond_strength_factor for m's initial bonds from c.bond.strength_cov and c.seed (left empty, every
// factor 1, when strength_cov is 0). Call after the bonds are made, before InitMechanics.
void AssignBondStrengthDisorder(const CaseSpec& c, Model* m);

}  // namespace mudcrack

#endif  // MUDCRACK_SAMPLE_BOND_DISORDER_H_
