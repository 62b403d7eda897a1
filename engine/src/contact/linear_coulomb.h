// Linear-spring Coulomb friction for unbonded and broken pairs that touch: a normal spring in
// compression only (no tension), a tangential spring K_s = K_n / k* capped at μ F_n (sliding).
//   F_n = K_n max(−g, 0), K_n = k_n A_c (the caller's per-area k_n and area);  |F_s| ≤ μ F_n
// When the surfaces separate the tangential spring is reset to zero.
#ifndef MUDCRACK_CONTACT_LINEAR_COULOMB_H_
#define MUDCRACK_CONTACT_LINEAR_COULOMB_H_

#include "mudcrack/contact_law.h"

namespace mudcrack {

class LinearCoulombLaw final : public ContactLaw {
 public:
  const char* name() const override { return "linear-coulomb"; }
  bool bonded() const override { return false; }
  ContactForce Compute(const ContactInput& in, ContactHistory& h) const override;
  static const ContactLaw* Instance();
};

}  // namespace mudcrack

#endif  // MUDCRACK_CONTACT_LINEAR_COULOMB_H_
