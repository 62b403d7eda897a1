// What the explicit (hydraulics.cpp) and implicit (hydraulics_implicit.cpp) water steps share per
// particle: the threshold for running in parallel, the other end of a bond, and the evaporation limit.
#ifndef MUDCRACK_STEP_HYDRAULIC_KERNELS_H_
#define MUDCRACK_STEP_HYDRAULIC_KERNELS_H_

#include <algorithm>
#include <cstdint>

namespace mudcrack {

// Below this many soil particles the loops run on one thread (fork/join would cost more than the work).
inline constexpr int32_t kHydraulicParallelMin = 4096;

// The other end of bond b seen from its end i (bond_i ^ bond_j ^ i: no branch).
inline int32_t OtherEnd(const int32_t* bond_i, const int32_t* bond_j, int32_t b, int32_t i) {
  return bond_i[b] ^ bond_j[b] ^ i;
}

// The water left when evaporation wants `wanted` of `water` [m³]: the residual limiter never takes it
// below w_floor = θr V; a particle already below keeps what it has.
inline double WaterAfterEvaporation(double water, double wanted, double w_floor) {
  const double left = water - wanted;
  if (wanted > 0.0 && left < w_floor) return std::min(water, w_floor);
  return left;
}

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_HYDRAULIC_KERNELS_H_
