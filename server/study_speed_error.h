// Speed against error, in the daemon (docs/speed-vs-error.md; the same figures, errors, tolerances and
// front as tests/benchmark/study.py): the figures of one run read from its summary.json,
// timeseries.csv and events.csv; its errors against the reference run of its seed; the score (the
// largest error ÷ tolerance over the scored metrics); and the Pareto front of (wall time, score) — a run
// is on it when no other run is at least as fast and as accurate and strictly better in one. Fills the
// speed-vs-error columns of a study's results table (study_results.h). Pure functions, no I/O.
#ifndef MUDCRACK_SERVER_STUDY_SPEED_ERROR_H_
#define MUDCRACK_SERVER_STUDY_SPEED_ERROR_H_

#include <limits>
#include <string>
#include <vector>

#include "study_results.h"

namespace mudcrack::server {

// An error of a run against its reference: its name (unit in the name), study.py's tolerance, what it is.
struct SpeedErrorMetric {
  const char* name;
  double tolerance;
  const char* what;
};
// e_w_fmc_pp, e_blocks, e_cif, e_mc_ss_rel, e_mc_sb_rel, e_wt_pp, e_topbot_pp.
const std::vector<SpeedErrorMetric>& SpeedErrorMetrics();
// Its index in SpeedErrorMetrics(); −1 for another name.
int SpeedErrorMetricIndex(const std::string& name);
// "e_w_fmc_pp, e_blocks, …", for an error message.
std::string SpeedErrorMetricNames();

// A run's output files' text ("" for a file it does not have).
struct RunOutputText {
  std::string summary, timeseries, events;
};

// The figures of one run compared at w* (or at its end). NaN where the run has no such figure.
struct SpeedRunFigures {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  bool ok = false;              // summary status ok, and w* reached when there is one
  double cost_s = kNaN;         // summary wall_seconds [s] (ChildCost)
  double w_fmc_pct = kNaN;      // mean w at the first macro-crack (NaN: none) [%]
  double blocks = kNaN;         // final blocks [count]
  double cif = kNaN;            // crack intensity factor at w* [-]
  double mc_ss_frac = kNaN;     // soil–soil bonds broken by w* ÷ soil–soil bonds [-]
  double mc_sb_frac = kNaN;     // the same, soil–boundary [-]
  double w_top_pct = kNaN;      // at w* [%]
  double w_bottom_pct = kNaN;   // at w* [%]
  std::vector<double> time_h, w_mean_pct;  // the w(t) curve of timeseries.csv
};

// has_at_w: CIF, top/bottom w from timeseries.csv where w_mean_pct first falls to at_w_pct (linear
// between rows) and the breaks from events.csv while the mean w was ≥ at_w_pct; otherwise CIF and
// top/bottom w from timeseries.csv's last row and the breaks from summary.json's micro-crack counts.
SpeedRunFigures ReadSpeedRunFigures(const RunOutputText& run, bool has_at_w, double at_w_pct);

// A child's cost [s]: its summary's wall_seconds, which covers its last attempt only; for a child that
// ran more than once (resumed or rerun after an interruption), the job's engine wall time over all its
// attempts when that is larger, so that an interrupted run does not look cheaper than it was.
double ChildCost(double summary_wall_s, int attempts, double job_wall_s);

// Per SpeedErrorMetrics(): |Δ| of the first macro-crack's w (+inf when only one run has one, 0 when
// neither), |Δ| of blocks and CIF, the relative |Δ| of each broken fraction (+inf against a reference
// of 0), max |Δ w_mean(t)| at the reference's sample times within both runs' span (pp), and the larger
// of |Δ w_top|, |Δ w_bottom|. NaN where either run lacks the figure.
std::vector<double> SpeedErrors(const SpeedRunFigures& run, const SpeedRunFigures& ref);

// max over the scored metrics (per SpeedErrorMetrics()) of error ÷ tolerance, NaN errors left out
// (NaN when all are); +inf for a run that is not ok.
double SpeedScore(bool ok, const std::vector<double>& errors, const std::vector<bool>& scored);

// Per point, whether it is on the Pareto front of (cost, score); points whose cost or score is not
// finite are never on it and dominate none.
std::vector<bool> ParetoFront(const std::vector<double>& cost, const std::vector<double>& score);

// Fills each row's speed-vs-error columns: rows[k] is compared with rows[reference_index[k]] (itself:
// a reference). A row without outputs (`has_figures` false: failed, cancelled or not run yet) has NaN
// errors and cost and an infinite score; a row whose reference has none has NaN errors and score.
void FillSpeedErrors(const std::vector<int>& reference_index, const std::vector<SpeedRunFigures>& figures,
                     const std::vector<bool>& has_figures, const std::vector<bool>& scored, StudyTable* table);

}  // namespace mudcrack::server

#endif  // MUDCRACK_SERVER_STUDY_SPEED_ERROR_H_
