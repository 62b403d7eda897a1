// ScoreMeasurement: a measurement's objective, Σ weight · residual², and each target's mean, scatter
// and residual over the seeds.
//
// A target's residual is the mean over its seeds of (observable − value) / tolerance. A seed whose run
// could not produce the observable (no macro-crack by the end of the run) counts as missing_penalty
// tolerances off, on the side the other seeds are off (above when no seed produced it): a penalty, never
// a silent zero, and one that cannot cancel a produced seed's error.
#include <cmath>

#include "mudcrack/calibration.h"

namespace mudcrack {

EvaluationRecord ScoreMeasurement(const CalibrationSpec& spec, int index, const std::vector<double>& x,
                                  const Measurement& m) {
  EvaluationRecord r;
  r.index = index;
  r.x = x;
  r.wall_s = m.wall_s;
  r.measurement = m;
  for (size_t k = 0; k < m.failures.size(); ++k) r.failures += (k ? "; " : "") + m.failures[k];
  for (size_t t = 0; t < spec.targets.size(); ++t) {
    const CalibrationTarget& target = spec.targets[t];
    const std::vector<std::optional<double>> none;
    const auto& seeds = t < m.per_seed.size() ? m.per_seed[t] : none;
    double sum = 0.0, sum2 = 0.0;
    int produced = 0;
    for (const auto& v : seeds)
      if (v) {
        sum += *v;
        ++produced;
      }
    const double mean = produced > 0 ? sum / produced : std::nan("");
    for (const auto& v : seeds)
      if (v) sum2 += (*v - mean) * (*v - mean);
    const int missing = static_cast<int>(seeds.size()) - produced;
    const int n = std::max<int>(1, static_cast<int>(seeds.size()));
    double residual = target.missing_penalty;  // no seed at all (or none produced it)
    if (produced > 0) {
      const double off = (mean - target.value) / target.tolerance;
      const double side = off < 0 ? -1.0 : 1.0;
      residual = (produced * off + missing * side * target.missing_penalty) / n;
    }
    r.mean.push_back(mean);
    r.sd.push_back(produced > 1 ? std::sqrt(sum2 / (produced - 1)) : std::nan(""));  // one seed: no spread known
    r.missing.push_back(seeds.empty() ? 1 : missing);
    r.residual.push_back(residual);
    r.objective += target.weight * residual * residual;
  }
  return r;
}

}  // namespace mudcrack
