// ApplyShrinkage: particle shrinkage from water loss (docs/model.md §3, the paper's Eqs. 42 and 23).
//
//   εsk_i = min(α_sh (w0 − max(w_i, w_SL)), ε_SL,i),   r_i = r0_i (1 − εsk_i)^(1/3)
//
// α_sh is per unit w (0.56 for the paper's 0.0056 per percent) and w_SL the shrinkage limit. The cap
// ε_SL,i = 1 − Vs_i (1 + w_SL Gs) / V0_i is the strain at which the particle's volume reaches that of
// saturated soil at the shrinkage limit, the smallest volume the soil can have. The paper's α_sh is
// steeper than the saturation line (Gs/(1 + e0) ≈ 0.51), so without the cap the volume would fall
// below the solids' own volume before w reaches w_SL (negative porosity); with it, εsk follows
// α_sh Δw exactly down to w ≈ 27 % (w0 = 1.6) and then stays at ε_SL ≈ 0.74. Above w0 (wetting) the
// strain goes negative: the particle swells back along the same line.
//
// Only soil particles change; boundary radii stay. Centres are not moved here: the mechanical
// relaxation does that when the driver decides the radius change is large enough.
#ifndef MUDCRACK_STEP_SHRINKAGE_H_
#define MUDCRACK_STEP_SHRINKAGE_H_

#include <cstdint>

#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// εsk of soil particle i at gravimetric water content w [-].
double ShrinkageStrain(const Model& m, int32_t i, double w);

// Sets s.shrink.strain and the soil radii from the current water (Eqs. 42, 23).
void ApplyShrinkage(const Model& m, State& s);

// max_i |r_i − r_at_update_i| / r_at_update_i over the soil particles [-].
double MaxRadiusChangeSinceUpdate(const Model& m, const State& s);

// ApplyShrinkage followed by MaxRadiusChangeSinceUpdate, in one pass over the particles (one parallel
// region instead of two): the same strains and radii, and it returns the same value bit for bit.
double ApplyShrinkageAndMeasureChange(const Model& m, State& s);

// Records the current soil radii, water and time as those of the last mechanical (geometry) update.
void MarkRadiusUpdate(const Model& m, State& s);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_SHRINKAGE_H_
