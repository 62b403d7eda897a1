// The optimisers a calibration may use: NLopt's derivative-free, bounded algorithms by name, over the
// unit cube of the parameters (each mapped to [lower, upper] linearly or logarithmically).
#ifndef MUDCRACK_CALIBRATION_OPTIMIZER_H_
#define MUDCRACK_CALIBRATION_OPTIMIZER_H_

#include <functional>
#include <string>
#include <vector>

#include "mudcrack/calibration.h"

namespace mudcrack {

// Physical value ↔ unit coordinate of one parameter.
double FromUnit(const CalibrationParameter& p, double u);
double ToUnit(const CalibrationParameter& p, double x);

// The first point: each parameter's initial value (the middle of its range when none is given).
std::vector<double> InitialPoint(const CalibrationSpec& spec);

// Why the optimiser stopped.
enum class OptimizerStop { kMaxEvaluations, kConverged, kStopped };

// Minimises f over the unit cube from `u0` with the named algorithm (ValidateCalibration checked it);
// f may ask to stop by setting *stop. Returns why it stopped; *message says more on an NLopt error.
OptimizerStop Minimize(const std::string& algorithm, const std::vector<double>& u0, double initial_step,
                       int max_evaluations, const std::function<double(const std::vector<double>&, bool* stop)>& f,
                       std::string* message);

}  // namespace mudcrack

#endif  // MUDCRACK_CALIBRATION_OPTIMIZER_H_
