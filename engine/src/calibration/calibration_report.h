// The calibration's outputs besides calibration.csv: calibration.json (the best point with each target's
// per-seed values and scatter, the starting point beside it) and the plots
// (calibration_objective.svg: objective against evaluation; calibration_targets.svg: each target
// against each parameter, the target line and its tolerance band).
#ifndef MUDCRACK_CALIBRATION_CALIBRATION_REPORT_H_
#define MUDCRACK_CALIBRATION_CALIBRATION_REPORT_H_

#include <string>

#include "mudcrack/calibration.h"

namespace mudcrack {

std::string CalibrationJson(const CalibrationSpec& spec, const CalibrationOutcome& outcome);
std::string ObjectivePlotSvg(const CalibrationSpec& spec, const CalibrationOutcome& outcome);
std::string TargetsPlotSvg(const CalibrationSpec& spec, const CalibrationOutcome& outcome);

}  // namespace mudcrack

#endif  // MUDCRACK_CALIBRATION_CALIBRATION_REPORT_H_
