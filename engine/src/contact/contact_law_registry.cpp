// The contact-law registry: one row per law. Add a law by writing it in engine/src/contact/ and adding
// its row here.
#include "contact/cohesive_frictional.h"
#include "contact/linear_coulomb.h"
#include "mudcrack/contact_law.h"

namespace mudcrack {

const std::vector<ContactLawInfo>& ContactLaws() {
  static const std::vector<ContactLawInfo> kLaws = {
      {"cohesive-frictional", "damage-plasticity bond of Nguyen et al. 2017 (docs/model.md §4), implicit return mapping",
       &CohesiveFrictionalLaw::Instance},
      {"linear-coulomb", "linear normal spring in compression with a Coulomb-capped tangential spring",
       &LinearCoulombLaw::Instance},
  };
  return kLaws;
}

const ContactLaw* FindContactLaw(const std::string& name) {
  for (const ContactLawInfo& l : ContactLaws())
    if (name == l.name) return l.instance();
  return nullptr;
}

const ContactLaw* DefaultBondLaw() { return CohesiveFrictionalLaw::Instance(); }
const ContactLaw* DefaultFrictionLaw() { return LinearCoulombLaw::Instance(); }

}  // namespace mudcrack
