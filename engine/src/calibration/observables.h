// Observables: what a calibration target reads from one run's outputs, written as a short expression.
//   summary.PATH                 a number in summary.json; PATH is dotted keys with optional [k] indices,
//                                e.g. summary.first_macro_crack.w_mean_pct, summary.blocks.rises[2].w_mean_pct,
//                                summary.loading.peak_stress_kpa
//   timeseries.COL@KEY=V         column COL of timeseries.csv where column KEY first reaches V (linear
//                                interpolation between the two rows around it; KEY may rise, like time_h,
//                                or fall, like w_mean_pct), e.g. timeseries.blocks@w_mean_pct=117.6
//   timeseries.COL/DEN@KEY=V     the ratio of two columns there, e.g.
//                                timeseries.microcracks_soil_boundary/microcracks_soil_soil@time_h=20
//   timeseries.COL@end           the last row's value
// A value the run could not produce (a null, an index past the end, a KEY value never reached, a zero
// denominator) is "not produced": the target charges its penalty. A key or column that does not exist at
// all is an error in the spec, reported with the keys that do.
#ifndef MUDCRACK_CALIBRATION_OBSERVABLES_H_
#define MUDCRACK_CALIBRATION_OBSERVABLES_H_

#include <optional>
#include <string>
#include <vector>

#include "mudcrack/status.h"

namespace mudcrack {

struct Observable {
  enum class Source { kSummary, kTimeseries };
  struct Step {
    std::string key;
    int index = -1;  // ≥ 0: an array index after the key
  };
  Source source = Source::kSummary;
  std::vector<Step> path;   // summary
  std::string column;       // timeseries
  std::string denominator;  // timeseries ratio ("" : none)
  std::string key;          // timeseries: the column it is read at ("" : the last row)
  double at = 0.0;
};

// Parses an expression; a malformed one gives InvalidArgument with what is allowed.
Status ParseObservable(const std::string& text, Observable* out);

// The observable's value in a run's outputs. *value is nullopt when the run did not produce it; the
// status is an error when the expression names something the outputs do not have.
Status ReadObservable(const Observable& o, const std::string& summary_json, const std::string& timeseries_csv,
                      std::optional<double>* value);

}  // namespace mudcrack

#endif  // MUDCRACK_CALIBRATION_OBSERVABLES_H_
