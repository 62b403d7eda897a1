// The relaxation-method registry: one row per method (the integrator and the inertial masses it uses).
#include "mudcrack/relaxation_method.h"

namespace mudcrack {

const std::vector<RelaxationMethod>& RelaxationMethods() {
  static const std::vector<RelaxationMethod> kMethods = {
      {"local-damping", "Cundall local damping on the physical masses", Integrator::kLocalDamping,
       MassScaling::kNone},
      {"density-scaling", "local damping, each soil particle's mass raised to the median critical step",
       Integrator::kLocalDamping, MassScaling::kRaiseToMedian},
      {"fire", "FIRE (Bitzek et al. 2006) on the physical masses", Integrator::kFire, MassScaling::kNone},
      {"fire-scaled", "FIRE on masses proportional to the stiffness (Jacobi-preconditioned FIRE)",
       Integrator::kFire, MassScaling::kMatchMedian},
  };
  return kMethods;
}

const RelaxationMethod* FindRelaxationMethod(const std::string& name) {
  for (const RelaxationMethod& r : RelaxationMethods())
    if (name == r.name) return &r;
  return nullptr;
}

bool UseRelaxationMethod(const std::string& name, MotionParams* mp) {
  const RelaxationMethod* r = FindRelaxationMethod(name);
  if (r == nullptr) return false;
  mp->integrator = r->integrator;
  mp->mass_scaling = r->mass_scaling;
  return true;
}

}  // namespace mudcrack
