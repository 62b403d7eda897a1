// ChildJobEvaluator: the calibration Evaluator of a calibration study (study_calibration.h). Measure()
// submits the evaluation's runs — every experiment at every seed, at the point proposed — as child jobs
// of the study (admitted as jobs, so they run on the daemon's executor, local workers or Slurm, and
// count against the owner's quotas and fair share), waits for them to end, and reads each target's
// observable from the children's summary.json and timeseries.csv. Evaluation i's runs are children
// i·R … i·R + R − 1 (R runs per evaluation), each labelled with its experiment, seed and point: after a
// daemon restart the replayed optimiser asks for the same evaluation again, and the children already
// there (done, or queued again by the scheduler) are matched by index and label and waited for, not
// submitted twice. A run whose case is refused at the point, or a child that failed or was cancelled,
// is a failed run (the target's missing penalty), as with `mudcrack calibrate`.
#ifndef MUDCRACK_SERVER_STUDY_EVALUATOR_H_
#define MUDCRACK_SERVER_STUDY_EVALUATOR_H_

#include <atomic>
#include <string>
#include <vector>

#include "job_service.h"
#include "job_types.h"
#include "metadata_store.h"
#include "mudcrack/calibration.h"

namespace mudcrack::server {

// The label of a calibration child: "e3 sr1 seed=2 strength=1.4 softening=2.5" (values as %.17g).
std::string CalibrationChildLabel(const CalibrationSpec& spec, int evaluation, size_t experiment, uint64_t seed,
                                  const std::vector<double>& x);

class ChildJobEvaluator : public Evaluator {
 public:
  // `stop` (set by a cancel or the daemon's shutdown) ends a wait early: the measurement is then
  // incomplete and RunCalibration, which sees the same flag, does not log it.
  ChildJobEvaluator(const CalibrationSpec& spec, const StudyRecord& study, int priority, JobService* jobs,
                    MetadataStore* store, std::string jobs_dir, const std::atomic<bool>* stop);

  Measurement Measure(const std::vector<double>& x, int index) override;

 private:
  // Submits the children of evaluation `index` not in the store yet; false (with *error) when the
  // study cannot go on (a store failure, a child at the index whose label is another point's).
  bool Submit(const std::vector<double>& x, int index, std::vector<RunOutputs>* runs, std::vector<int64_t>* ids,
              std::string* error);
  // Waits until every child in `ids` (0: none) ended; false when stopped first.
  bool Wait(const std::vector<int64_t>& ids);

  const CalibrationSpec& spec_;
  StudyRecord study_;
  int priority_;
  User owner_;
  JobService* jobs_;
  MetadataStore* store_;
  std::string jobs_dir_;
  const std::atomic<bool>* stop_;
};

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_STUDY_EVALUATOR_H_
