// Calibration spec files: the JSON form of mudcrack.v1.Calibration checked against its schema (every
// problem with its JSON path, as for a case) and resolved into the engine's CalibrationSpec, each
// experiment's case resolved like `mudcrack run CASE --set ...` (preset, file, overrides).
#ifndef MUDCRACK_PROTO_CONVERT_CALIBRATION_CONVERT_H_
#define MUDCRACK_PROTO_CONVERT_CALIBRATION_CONVERT_H_

#include <string>
#include <vector>

#include "mudcrack/calibration.h"
#include "mudcrack/status.h"

namespace mudcrack {

// Resolves and validates a spec. `spec_dir` is where relative case_file paths start. Problems go to
// *problems (JSON paths such as "experiments[0].case.hydraulics.n", "targets[1].tolerance"); the status
// is InvalidArgument when there is one.
Status ResolveCalibration(const std::string& json_text, const std::string& spec_dir, CalibrationSpec* out,
                          std::vector<FieldViolation>* problems);

}  // namespace mudcrack

#endif  // MUDCRACK_PROTO_CONVERT_CALIBRATION_CONVERT_H_
