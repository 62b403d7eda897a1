// ContactLaw: the interface every pair law implements (bonds and frictional contacts alike), and the
// registry that names them. A law is a pure constitutive update for one pair and one step: the caller
// (engine/src/step/bond_batch.h, contact_forces.cpp) does the kinematics — normal, opening, the shear
// increment from the relative velocity at the contact point, rotation of the history into the current
// contact plane — and the law turns them into stresses and forces and updates the pair's history.
//
// Conventions: n is the unit normal from particle i to particle j; the normal displacement u_n is
// positive in opening (tension); the shear displacement u_s is the motion of j's contact point relative
// to i's, in the contact plane. The returned force is the force ON i FROM j: a tensile bond pulls i
// towards j (+n), a sheared spring drags i along u_s. SI units.
//
// Thread safety: Compute is const and touches only its arguments; laws are stateless singletons owned
// by the registry, safe to call concurrently for different pairs.
//
// Adding a law: implement ContactLaw in engine/src/contact/<law>.{h,cpp} and add one row to
// engine/src/contact/contact_law_registry.cpp.
#ifndef MUDCRACK_CONTACT_LAW_H_
#define MUDCRACK_CONTACT_LAW_H_

#include <cstdint>
#include <string>
#include <vector>

#include "mudcrack/model.h"
#include "mudcrack/vec3.h"

namespace mudcrack {

// Per-pair parameters, resolved by the caller from the model's tables (bonds: BondState's cache).
struct PairParams {
  double kn = 0.0;         // normal stiffness per unit area k_n0 [Pa/m]
  double area = 0.0;       // contact area A_c [m²]
  double strength = 0.0;   // bonds: σt0 = σs0 [Pa]
  double softening = 0.0;  // bonds: u0n = u0s [m]
  double friction = 0.0;   // contacts: Coulomb μ of this pair [-]
};

struct ContactInput {
  double un = 0.0;                  // bonds: u_n = g − g_bond; contacts: the surface gap g (< 0: overlap) [m]
  Vec3 dus = Vec3::Zero();          // shear displacement increment of this step, in the contact plane [m]
  Vec3 normal = Vec3::UnitZ();      // unit normal i → j
  PairParams pair;
  const BondParams* bond = nullptr;          // model-level bond parameters (bond laws)
  const FrictionParams* friction = nullptr;  // model-level contact parameters (contact laws)
};

// The named history of one pair, expressed in the current contact plane (the caller rotates vectors).
// Bond laws use every field; frictional laws use `us` (the tangential spring) only.
struct ContactHistory {
  double un_plastic = 0.0;          // plastic normal displacement u_n^p [m]
  Vec3 us = Vec3::Zero();           // total shear displacement (contacts: elastic spring) [m]
  Vec3 us_plastic = Vec3::Zero();   // plastic shear displacement [m]
  double plastic_n = 0.0;           // accumulated |δu_n^p| [m]
  double plastic_s = 0.0;           // accumulated |δu_s^p| [m]
  double damage = 0.0;              // D ∈ [0, 1]
  double mode_angle = 0.0;          // bonds: damage-weighted mean yield-point stress angle (BondState) [rad]
};

struct ContactForce {
  double sigma_n = 0.0;             // normal stress, + tension [Pa] (contacts: F_n / A_c)
  Vec3 force = Vec3::Zero();        // force on i from j [N]
  double kn = 0.0;                  // normal stiffness K_n = k_n A_c of the pair [N/m] (for Eq. 41)
  double ks = 0.0;                  // shear stiffness K_s [N/m] (for Eq. 41)
  bool broken = false;              // bonds: D reached D_break in this step
  bool touching = false;            // contacts: the surfaces overlap (a force acts)
};

// The bond stage's arrays for one step (engine/src/step/bond_batch.h), for ComputeBonds.
struct BondBatch;

class ContactLaw {
 public:
  virtual ~ContactLaw() = default;
  virtual const char* name() const = 0;
  // True for bond laws (intact bonds), false for laws of unbonded and broken touching pairs.
  virtual bool bonded() const = 0;
  // One step: updates `h` and returns the forces. Never returns non-finite values for finite input.
  virtual ContactForce Compute(const ContactInput& in, ContactHistory& h) const = 0;
  // Optional batched kernel of a bond law: this step's kinematics and update of the intact bonds
  // [k0, k1) of `batch`, their history, stress and force written back; a bond that breaks is marked 2
  // in batch.broken. Returns how many broke. The default takes the bonds one by one through Compute
  // (engine/src/step/bond_batch.cpp); a law may override it with a faster path that gives the same
  // results. Called concurrently for disjoint ranges.
  virtual int64_t ComputeBonds(const BondBatch& batch, int32_t k0, int32_t k1) const;
};

struct ContactLawInfo {
  const char* name;
  const char* description;
  const ContactLaw* (*instance)();  // the law's singleton
};

// All registered laws, in registry order.
const std::vector<ContactLawInfo>& ContactLaws();
// nullptr when no law has that name.
const ContactLaw* FindContactLaw(const std::string& name);
// The laws a model without one (Model::bond_law or friction_law null, as in hand-built test models)
// uses: the paper's bond and the linear Coulomb contact.
const ContactLaw* DefaultBondLaw();
const ContactLaw* DefaultFrictionLaw();

}  // namespace mudcrack

#endif  // MUDCRACK_CONTACT_LAW_H_
