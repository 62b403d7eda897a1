// VanGenuchtenLaw: the van Genuchten–Mualem retention, conductivity and diffusivity of docs/model.md §3
// (the paper's Eqs. 24–25), with the Se → 1 guard on the diffusivity.
#ifndef MUDCRACK_HYDRAULICS_VAN_GENUCHTEN_H_
#define MUDCRACK_HYDRAULICS_VAN_GENUCHTEN_H_

#include "mudcrack/hydraulic_law.h"

namespace mudcrack {

// With m = 1 − 1/n and α in 1/m of water head (HydraulicParams::alpha_per_m):
//   Se = [1 + (α|h|)^n]^(−m)
//   K(Se) = Ks Se^½ [1 − (1 − Se^(1/m))^m]²
//   D(Se) = (1−m) Ks / (α m (θs − θr)) · Se^(½ − 1/m) · [(1 − Se^(1/m))^(−m) + (1 − Se^(1/m))^m − 2]
// D diverges at Se = 1; it is evaluated at min(Se, 1 − saturation_guard). The bracket is computed as
// E²/(1 + E) with E = (1 − Se^(1/m))^(−m) − 1, which has no cancellation at small Se, and Se^(½ − 1/m)
// as √Se / Se^(1/m): two pow calls, pow + log1p + expm1 at the dry end (van_genuchten.cpp).
class VanGenuchtenLaw final : public HydraulicLaw {
 public:
  const char* name() const override { return "van-genuchten"; }
  double Diffusivity(double theta, const HydraulicParams& p) const override;
  void Diffusivities(const double* theta, double* d, int32_t count, const HydraulicParams& p) const override;
  double Conductivity(double theta, const HydraulicParams& p) const override;
  double SuctionHead(double theta, const HydraulicParams& p) const override;
};

}  // namespace mudcrack

#endif  // MUDCRACK_HYDRAULICS_VAN_GENUCHTEN_H_
