// A study's aggregate: its state from its children's (StudyCounts), and its results table — one row per
// child with the key figures of the child's summary.json (the engine's own end-of-run file, the same
// whichever executor ran the child) — with count, mean, sample standard deviation, min and max of each
// figure over the children that succeeded, and the table as CSV (with a speed-vs-error study's errors,
// score and Pareto front, study_speed_error.h). Pure functions, no I/O.
#ifndef MUDCRACK_SERVER_STUDY_RESULTS_H_
#define MUDCRACK_SERVER_STUDY_RESULTS_H_

#include <limits>
#include <string>
#include <vector>

#include "job_types.h"

namespace mudcrack::server {

struct StudyCounts {
  int queued = 0;
  int running = 0;
  int succeeded = 0;
  int failed = 0;
  int cancelled = 0;
  JobState state = JobState::kQueued;  // of the study as a whole (see CountChildren)
};

// Counts children by state. The study is RUNNING while any child runs (or some have ended and others
// wait), QUEUED while all wait, and once every child is final: CANCELLED when a cancel was asked,
// else FAILED when any child failed or was cancelled, else SUCCEEDED.
StudyCounts CountChildren(const std::vector<JobRecord>& children, bool cancel_requested);

// One figure of the table: its column name (unit in the name) and its path in summary.json.
struct StudyMetric {
  const char* column;
  const char* json_pointer;
};
const std::vector<StudyMetric>& StudyMetrics();

struct StudyRow {
  JobRecord job;                // the child (id, index, label, state, error)
  bool has_summary = false;     // its summary.json was read
  std::vector<double> values;   // per StudyMetrics(); NaN where the summary has no such figure
  // speed_vs_error only (study_speed_error.h):
  std::vector<double> errors;   // per SpeedErrorMetrics(), against its reference
  double score = std::numeric_limits<double>::quiet_NaN();
  bool pareto = false;          // on the front of (cost_s, score)
  bool is_reference = false;
  int reference_index = -1;     // the study index of the child it is compared with
  double cost_s = std::numeric_limits<double>::quiet_NaN();  // summary wall_seconds [s]
};

struct MetricStats {
  int n = 0;                    // succeeded children with the figure [count]
  double mean = 0.0;
  double stddev = 0.0;          // sample standard deviation (n − 1; 0 for n = 1)
  double min = 0.0;
  double max = 0.0;
};

struct StudyTable {
  std::vector<StudyRow> rows;
  std::vector<MetricStats> stats;  // per StudyMetrics()
  bool speed_vs_error = false;     // the rows' speed-vs-error columns are filled
  std::vector<bool> scored;        // speed_vs_error: per SpeedErrorMetrics(), in the score
};

// The figures of a summary.json's text; false (values untouched) when it is not a summary.
bool ReadSummaryFigures(const std::string& summary_json, std::vector<double>* values);
// Fills table->stats from its rows.
void AggregateStudy(StudyTable* table);
// index,job_id,label,state,<metrics…> with one row per child, then mean/stddev/min/max/n rows
// (label column empty, state column the statistic's name). Numbers with 17 significant digits. A
// speed-vs-error table has after the metrics reference_index,is_reference,cost_s,<errors…>,score,pareto
// (an infinite error or score as "inf"; empty in the statistics rows).
std::string StudyCsv(const StudyTable& table);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_STUDY_RESULTS_H_
