// calibration.csv: one row per evaluation, appended and synced as each completes, so the file is also
// the calibration's checkpoint; a resumed calibration reads it back and replays the optimiser through
// the points it holds (the optimisers are deterministic: the same values give the same next point).
#ifndef MUDCRACK_CALIBRATION_EVALUATION_LOG_H_
#define MUDCRACK_CALIBRATION_EVALUATION_LOG_H_

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "mudcrack/calibration.h"

namespace mudcrack {

// The header: evaluation, objective, wall_s, each parameter, per target its mean, _sd, _missing,
// _residual and _seeds (each seed's value, ';'-separated, "na" for a seed that did not produce it), then
// failures.
std::string EvaluationLogHeader(const CalibrationSpec& spec);
// One row; numbers round-trip exactly (17 significant digits), NaN is an empty cell.
std::string EvaluationLogRow(const CalibrationSpec& spec, const EvaluationRecord& r);

// Reads the rows of a log written for `spec`; a missing file gives no rows. A log whose header is not
// this spec's is refused (InvalidArgument naming the first column that differs); a torn last line (a
// kill while writing) is dropped.
Status ReadEvaluationLog(const std::string& path, const CalibrationSpec& spec, std::vector<EvaluationRecord>* rows);

// Appends rows to the log. Open rewrites the file as the header and `rows` (what ReadEvaluationLog read
// back, so a torn last line is dropped), then appends after them.
class EvaluationLog {
 public:
  static Status Open(const std::string& path, const CalibrationSpec& spec, const std::vector<EvaluationRecord>& rows,
                     std::unique_ptr<EvaluationLog>* out);
  ~EvaluationLog();
  Status Append(const EvaluationRecord& r);  // written, flushed and fsync'ed

 private:
  EvaluationLog(std::FILE* f, const CalibrationSpec& spec) : file_(f), spec_(spec) {}
  std::FILE* file_;
  const CalibrationSpec& spec_;
};

}  // namespace mudcrack

#endif  // MUDCRACK_CALIBRATION_EVALUATION_LOG_H_
