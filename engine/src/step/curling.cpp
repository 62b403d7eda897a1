// MeasureCurling: the rise of the layer's edges over its centre — mean vertical displacement of the
// soil in the edge band minus that of the central region, bands by initial position (definitions in
// crack_analysis.h).
#include "step/crack_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mudcrack::crack_metrics {

void MeasureCurling(const Model& m, const State& s, const CrackAnalysisOptions& o, Sample* out) {
  const int32_t n_soil = m.n_soil;
  const MouldShape g = FindMould(m);
  const bool two_d = m.dimension == 2;
  const bool along_x = two_d || (g.hi_x - g.lo_x) >= (g.hi_y - g.lo_y);
  const double half = 0.5 * (along_x ? g.hi_x - g.lo_x : g.hi_y - g.lo_y);
  double dz_edge = 0, dz_centre = 0;
  int64_t n_edge = 0, n_centre = 0;
  const int32_t n_pos = std::min<int32_t>(n_soil, static_cast<int32_t>(s.particles.x.size()));
  for (int32_t i = 0; i < n_pos; ++i) {
    const Vec3& p0 = m.position0[i];
    double rho;
    if (g.circular)
      rho = g.radius > 0 ? std::hypot(p0.x() - g.cx, p0.y() - g.cy) / g.radius : 0.0;
    else
      rho = half > 0 ? std::abs(along_x ? p0.x() - g.cx : p0.y() - g.cy) / half : 0.0;
    const double dz = s.particles.x[i].z() - p0.z();
    if (rho >= o.edge_band) {
      dz_edge += dz;
      ++n_edge;
    } else if (rho <= o.centre_band) {
      dz_centre += dz;
      ++n_centre;
    }
  }
  out->curling = (n_edge > 0 && n_centre > 0) ? dz_edge / n_edge - dz_centre / n_centre : 0.0;
}

}  // namespace mudcrack::crack_metrics
