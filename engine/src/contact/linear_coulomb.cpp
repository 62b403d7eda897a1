// LinearCoulombLaw: normal spring in compression, tangential spring with a Coulomb cap.
#include "contact/linear_coulomb.h"

#include <cmath>

namespace mudcrack {

ContactForce LinearCoulombLaw::Compute(const ContactInput& in, ContactHistory& h) const {
  ContactForce out;
  const double kn = in.pair.kn * in.pair.area;
  const double ratio = in.friction != nullptr ? in.friction->stiffness_ratio : 2.0;
  out.kn = kn;
  out.ks = kn / ratio;
  if (in.un >= 0.0) {  // apart: no force, the tangential spring forgets
    h.us.setZero();
    return out;
  }
  out.touching = true;
  const double fn = -kn * in.un;  // > 0, pushes i away from j
  h.us += in.dus;
  Vec3 fs = out.ks * h.us;
  const double cap = in.pair.friction * fn;
  const double fs_norm = fs.norm();
  if (fs_norm > cap) {  // sliding: the spring is shortened to the Coulomb limit
    const double s = fs_norm > 0.0 ? cap / fs_norm : 0.0;
    h.us *= s;
    fs *= s;
  }
  out.sigma_n = in.pair.area > 0.0 ? -fn / in.pair.area : 0.0;
  out.force = -fn * in.normal + fs;
  return out;
}

const ContactLaw* LinearCoulombLaw::Instance() {
  static const LinearCoulombLaw kLaw;
  return &kLaw;
}

}  // namespace mudcrack
