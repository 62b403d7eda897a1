// HydraulicLaw: the unsaturated-flow constitutive relations of the soil (docs/model.md §3) behind one
// interface, chosen by name from a registry (engine/src/hydraulics/hydraulic_law_registry.cpp), the way
// contact laws are. A law is stateless: it reads its parameters from Model::hydraulics on every call, so
// one registered instance serves every model and every thread.
//
// Units: θ volumetric water content [-]; D diffusivity [m²/s]; K conductivity [m/s]; suction head
// |h| in metres of water. Every function returns a finite value for every finite θ (the van Genuchten
// diffusivity, infinite at Se = 1, is evaluated at min(Se, 1 − saturation_guard)).
#ifndef MUDCRACK_HYDRAULIC_LAW_H_
#define MUDCRACK_HYDRAULIC_LAW_H_

#include <cstdint>
#include <string>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/status.h"

namespace mudcrack {

class HydraulicLaw {
 public:
  virtual ~HydraulicLaw() = default;
  // The name it is registered under (e.g. "van-genuchten").
  virtual const char* name() const = 0;
  // Macroscopic water diffusivity D(θ) = K(θ) d|h|/dθ [m²/s], ≥ 0 and finite.
  virtual double Diffusivity(double theta, const HydraulicParams& p) const = 0;
  // D(θ) of `count` water contents at once, d[k] = Diffusivity(theta[k], p) bit for bit (the arrays do
  // not overlap). The hydraulic step calls this once per thread block; a law overrides it to hoist its
  // θ-independent constants and the virtual dispatch out of the loop.
  virtual void Diffusivities(const double* theta, double* d, int32_t count, const HydraulicParams& p) const {
    for (int32_t k = 0; k < count; ++k) d[k] = Diffusivity(theta[k], p);
  }
  // Hydraulic conductivity K(θ) [m/s].
  virtual double Conductivity(double theta, const HydraulicParams& p) const = 0;
  // Matric suction head |h| [m of water] (0 at or above saturation).
  virtual double SuctionHead(double theta, const HydraulicParams& p) const = 0;
};

struct HydraulicLawInfo {
  const char* name;
  const char* description;
  const HydraulicLaw* law;  // static lifetime
};

// Every registered law, in registry order.
const std::vector<HydraulicLawInfo>& HydraulicLaws();
// nullptr when no law has that name.
const HydraulicLaw* FindHydraulicLaw(const std::string& name);

// Effective saturation Se = (θ − θr)/(θs − θr), clamped to [0, 1].
double EffectiveSaturation(double theta, const HydraulicParams& p);

// Metres of water head per kPa (1 kPa / (ρw g) with ρw = 1000 kg/m³, g = 9.80665 m/s²).
inline constexpr double kMetresOfWaterPerKpa = 0.101971621;

// Converts the van Genuchten α given in `unit` ("1/m" of water head, "1/kPa" or "1/cm" of water head)
// to 1/m of water head. InvalidArgument naming hydraulics.alpha_unit for any other unit.
Status AlphaPerMetre(double alpha, const std::string& unit, double* alpha_per_m);

}  // namespace mudcrack

#endif  // MUDCRACK_HYDRAULIC_LAW_H_
