// The hydraulic-law registry (one row per law), effective saturation and the α unit conversion.
#include <algorithm>

#include "hydraulics/constant_diffusivity.h"
#include "hydraulics/van_genuchten.h"
#include "mudcrack/hydraulic_law.h"

namespace mudcrack {

const std::vector<HydraulicLawInfo>& HydraulicLaws() {
  static const VanGenuchtenLaw kVanGenuchten;
  static const ConstantDiffusivityLaw kConstant;
  static const std::vector<HydraulicLawInfo> kLaws = {
      {"van-genuchten", "van Genuchten–Mualem retention and diffusivity (Eqs. 24–25)", &kVanGenuchten},
      {"constant", "constant diffusivity (verification)", &kConstant},
  };
  return kLaws;
}

const HydraulicLaw* FindHydraulicLaw(const std::string& name) {
  for (const HydraulicLawInfo& l : HydraulicLaws())
    if (name == l.name) return l.law;
  return nullptr;
}

double EffectiveSaturation(double theta, const HydraulicParams& p) {
  return std::clamp((theta - p.theta_r) / (p.theta_s - p.theta_r), 0.0, 1.0);
}

Status AlphaPerMetre(double alpha, const std::string& unit, double* alpha_per_m) {
  // α|h| is dimensionless, so α per metre = α per unit × (units per metre of head).
  if (unit == "1/m") {
    *alpha_per_m = alpha;
  } else if (unit == "1/kPa") {
    *alpha_per_m = alpha / kMetresOfWaterPerKpa;
  } else if (unit == "1/cm") {
    *alpha_per_m = alpha * 100.0;
  } else {
    return Status::InvalidArgument("hydraulics.alpha_unit: must be \"1/m\", \"1/kPa\" or \"1/cm\" (got \"" + unit +
                                   "\")");
  }
  return Status::Ok();
}

}  // namespace mudcrack
