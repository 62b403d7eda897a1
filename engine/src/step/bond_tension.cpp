// MeasureBondTension: over the intact bonds, the fraction in tension and the mean normal force of the
// tensile and of the compressive ones, and the fraction in compression (definitions in crack_analysis.h).
#include "step/crack_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mudcrack::crack_metrics {

void MeasureBondTension(const Model& m, const State& s, Sample* out) {
  const size_t nb = static_cast<size_t>(m.n_bonds0());
  const BondState& b = s.bonds;
  const bool have_stress = b.normal_stress.size() == nb;
  const bool have_force = b.force.size() == nb && b.normal.size() == nb;
  const bool have_area = b.area.size() == nb;
  const bool have_broken = b.broken.size() == nb;
  int64_t intact = 0, n_tension = 0, n_compression = 0;
  double f_tension = 0.0, f_compression = 0.0;
  if (have_stress) {
    for (size_t c = 0; c < nb; ++c) {
      if (have_broken && b.broken[c]) continue;
      ++intact;
      const double sn = b.normal_stress[c];
      if (sn == 0.0) continue;
      const double fn = have_force ? std::abs(b.force[c].dot(b.normal[c])) : (have_area ? std::abs(sn) * b.area[c] : 0.0);
      if (sn > 0.0) {
        ++n_tension;
        f_tension += fn;
      } else {
        ++n_compression;
        f_compression += fn;
      }
    }
  }
  out->tension_fraction = intact > 0 ? static_cast<double>(n_tension) / static_cast<double>(intact) : 0.0;
  out->compression_fraction = intact > 0 ? static_cast<double>(n_compression) / static_cast<double>(intact) : 0.0;
  out->mean_tensile_force = n_tension > 0 ? f_tension / static_cast<double>(n_tension) : 0.0;
  out->mean_compressive_force = n_compression > 0 ? f_compression / static_cast<double>(n_compression) : 0.0;
}

}  // namespace mudcrack::crack_metrics
