// Vec3: the engine's 3-vector (positions, velocities, forces), an Eigen fixed-size vector of doubles.
// 2D scenes use the x–z plane (z up) and keep y ≡ 0, so one code path serves discs and spheres.
#ifndef MUDCRACK_VEC3_H_
#define MUDCRACK_VEC3_H_

#include <Eigen/Core>

namespace mudcrack {

using Vec3 = Eigen::Vector3d;

}  // namespace mudcrack

#endif  // MUDCRACK_VEC3_H_
