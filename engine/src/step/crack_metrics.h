// The crack analyser's internal pieces, one file each (the definitions are in crack_analysis.h):
// the mould outline (crack_analysis.cpp), the water content of the layer's halves (water_profile.cpp),
// bond tension (bond_tension.cpp) and edge curling (curling.cpp). Micro-crack tallies
// (microcracks.cpp), soil blocks (soil_blocks.cpp) and the top view (top_view.cpp) are CrackAnalyzer's
// own members.
#ifndef MUDCRACK_STEP_CRACK_METRICS_H_
#define MUDCRACK_STEP_CRACK_METRICS_H_

#include "mudcrack/model.h"
#include "mudcrack/observer.h"
#include "mudcrack/state.h"
#include "step/crack_analysis.h"

namespace mudcrack::crack_metrics {

// Mould interior in x–y (z ignored), from the model's box, or the soil's initial extent if unset.
struct MouldShape {
  bool circular = false;
  double lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;  // [m]
  double cx = 0, cy = 0, radius = 0;              // [m]
};
MouldShape FindMould(const Model& m);

// w_mean, w_top, w_bottom of *out: solids-weighted means, overall and by initial half of the layer.
void MeasureWaterProfile(const Model& m, const State& s, Sample* out);
// tension_fraction, mean_tensile_force, mean_compressive_force of *out, over the intact bonds.
void MeasureBondTension(const Model& m, const State& s, Sample* out);
// curling of *out: edge band minus centre region, vertical displacement since the start.
void MeasureCurling(const Model& m, const State& s, const CrackAnalysisOptions& o, Sample* out);

}  // namespace mudcrack::crack_metrics

#endif  // MUDCRACK_STEP_CRACK_METRICS_H_
