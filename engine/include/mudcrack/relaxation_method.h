// Relaxation methods: how the quasi-static relaxations of a run integrate motion, as registry rows
// (name, description, integrator, mass scaling). ModelParamsFromCase resolves the case's
// motion.relaxation to the row's typed fields in MotionParams once per run; IntegrateMotion and the
// inertial masses (engine/src/step/) dispatch on those fields and never see the name.
//
// Adding a method: one row in engine/src/step/relaxation_method_registry.cpp; a new integrator or mass
// scaling also needs its enum value (mudcrack/model.h) and its case in integration.cpp / mass_properties.cpp.
#ifndef MUDCRACK_RELAXATION_METHOD_H_
#define MUDCRACK_RELAXATION_METHOD_H_

#include <string>
#include <vector>

#include "mudcrack/model.h"

namespace mudcrack {

struct RelaxationMethod {
  const char* name;
  const char* description;
  Integrator integrator;
  MassScaling mass_scaling;
};

// All registered methods, in registry order.
const std::vector<RelaxationMethod>& RelaxationMethods();
// nullptr when no method has that name.
const RelaxationMethod* FindRelaxationMethod(const std::string& name);
// Sets mp's integrator and mass scaling from the named method; false (mp unchanged) when there is none.
bool UseRelaxationMethod(const std::string& name, MotionParams* mp);

}  // namespace mudcrack

#endif  // MUDCRACK_RELAXATION_METHOD_H_
