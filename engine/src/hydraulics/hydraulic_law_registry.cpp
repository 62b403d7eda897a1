// The hydraulic-law registry (one row per law), effective saturation and the α unit conversion.
#include <algorithm>

#include "hydraulics/constant_diffusivity.h"
#include "hydraulics/van_genuchten.h"
#include "mudcrack/case_options.h"
#include "mudcrack/hydraulic_law.h"
#include "util/text.h"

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
  AlphaUnit u{};
  if (!ParseOption(kAlphaUnitNames, unit, &u)) {
    return Status::InvalidArgument("hydraulics.alpha_unit: must be one of " + QuotedList(OptionNames(kAlphaUnitNames)) +
                                   " (got \"" + unit + "\")");
  }
  // α|h| is dimensionless, so α per metre = α per unit × (units per metre of head).
  switch (u) {
    case AlphaUnit::kPerMetre: *alpha_per_m = alpha; break;
    case AlphaUnit::kPerKilopascal: *alpha_per_m = alpha / kMetresOfWaterPerKpa; break;
    case AlphaUnit::kPerCentimetre: *alpha_per_m = alpha * 100.0; break;
  }
  return Status::Ok();
}

}  // namespace mudcrack
