// BondBatch: one step's view of the bond stage's arrays, handed to a bond law's batched kernel
// (ContactLaw::ComputeBonds), and the per-bond kinematics every kernel shares (BondKinematicsOf) with
// the law-agnostic update through ContactLaw::Compute (ComputeBondThroughLaw).
//
// Kinematics of bond k (the caller's job by the ContactLaw contract): normal n = (x_j − x_i)/|x_j − x_i|
// (the last one where the centres coincide), opening u_n = g − gap0, the shear increment from the
// relative velocity of the contact points (rotations included) over the step, projected on the contact
// plane, and the stored shear vectors rotated into the current plane (projected, length kept).
#ifndef MUDCRACK_STEP_BOND_BATCH_H_
#define MUDCRACK_STEP_BOND_BATCH_H_

#include <Eigen/Geometry>

#include <cstdint>

#include "mudcrack/contact_law.h"
#include "mudcrack/model.h"
#include "mudcrack/state.h"

namespace mudcrack {

// Raw pointers, so that the compiler keeps them in registers instead of reloading every vector's data
// pointer after each store (it cannot prove a store into one array leaves the others' headers alone).
struct BondBatch {
  const Model* m;
  BondState* b;
  const ContactLaw* law;
  double dt, inv_ratio, tan_phi, tol;  // Δt [s], 1/k*, tanφ, the yield tolerance relative to c²
  const int32_t* bond_i;
  const int32_t* bond_j;
  const Vec3* x;
  const Vec3* v;
  const Vec3* omega;
  const double* radius;
  uint8_t* broken;  // a kernel marks a bond that breaks with 2 (ComputeBondForces records it, then 1)
  const double* gap0;
  const double* kn;
  const double* strength;
  const double* area;
  double* damage;
  double* un_plastic;
  double* normal_stress;
  Vec3* us;
  Vec3* us_plastic;
  Vec3* normal;
  Vec3* force;
};

// Projects v onto the plane normal to n: the rotation of the contact plane over one step (the length
// lost, 1 − cos of the step's rotation angle, is ~1e-12 per step).
inline Vec3 IntoPlane(const Vec3& v, const Vec3& n) { return v - v.dot(n) * n; }

// Bond k's kinematics of this step; us and us_plastic are the stored vectors in the current plane,
// us with this step's increment added.
struct BondKinematics {
  Vec3 n, dus, us, usp;
  double un = 0.0;
  bool plastic_shear = false;  // the stored plastic shear is not zero
};

inline BondKinematics BondKinematicsOf(const BondBatch& a, int32_t k) {
  const Vec3* __restrict x = a.x;
  const Vec3* __restrict v = a.v;
  const Vec3* __restrict omega = a.omega;
  const double* __restrict radius = a.radius;
  BondKinematics kin;
  const int32_t i = a.bond_i[k], j = a.bond_j[k];
  const Vec3 d = x[j] - x[i];
  const double dist = d.norm();
  kin.n = dist > 0.0 ? Vec3(d / dist) : a.normal[k];
  const Vec3& n = kin.n;
  const double ri = radius[i], rj = radius[j];
  // relative velocity of j's contact point with respect to i's, tangential part over the step
  const Vec3 vr = (v[j] - omega[j].cross(rj * n)) - (v[i] + omega[i].cross(ri * n));
  kin.dus = (vr - vr.dot(n) * n) * a.dt;
  kin.un = dist - ri - rj - a.gap0[k];
  kin.us = IntoPlane(a.us[k], n) + kin.dus;
  const Vec3& usp_old = a.us_plastic[k];
  kin.plastic_shear = usp_old.x() != 0.0 || usp_old.y() != 0.0 || usp_old.z() != 0.0;
  kin.usp = kin.plastic_shear ? IntoPlane(usp_old, n) : usp_old;
  return kin;
}

// Intact bond k through a.law->Compute, its history and force written back. Returns 1 when it broke
// (marked 2), else 0.
int64_t ComputeBondThroughLaw(const BondBatch& a, int32_t k, const BondKinematics& kin);

}  // namespace mudcrack

#endif  // MUDCRACK_STEP_BOND_BATCH_H_
