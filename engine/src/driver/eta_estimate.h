// EtaEstimator: a drying run's estimated wall time left, from its own recent pace. For each of the case's
// stop criteria it estimates the physical time left — the end time directly; the end mean w from the
// drying rate, as the recent loss of w per unit of evaporation demand carried forward along the demand
// schedule E(t) (so a run whose room dries more slowly later is not assumed to keep its early pace) —
// takes the nearest, and converts it to wall time at the recent wall seconds per physical second; a
// wall-time budget counts directly. "Recent" is the latest half of the physical time this attempt ran.
//
// The previous estimate (wall so far × (1 − progress) / progress) was far too low for runs that stop on
// a water content: w falls fastest early, so its fraction runs ahead of the time left.
#ifndef MUDCRACK_DRIVER_ETA_ESTIMATE_H_
#define MUDCRACK_DRIVER_ETA_ESTIMATE_H_

#include <deque>

#include "mudcrack/model.h"

namespace mudcrack {

class EtaEstimator {
 public:
  // m must outlive the estimator (its stop criteria and evaporation schedule are read on each call).
  explicit EtaEstimator(const Model& m) : m_(m) {}

  // Records the run at physical time `time` [s] with mean water content `w_mean` [-] (the one the stop
  // criterion compares) after `wall` seconds of this attempt, and returns the estimated wall time left
  // [s], or −1 when unknown (not yet two distinct times, or no criterion reachable at the recent pace).
  double Update(double time, double w_mean, double wall);

  // The physical time left until the mean w reaches `end_w` [s] at the recent drying rate, from the
  // latest Update (infinity when it does not fall, or the schedule's demand ends before it gets there).
  double TimeToWater(double end_w) const;

 private:
  struct Point {
    double time, w, wall;
  };
  const Model& m_;
  std::deque<Point> points_;  // from the start of the recent window to the latest Update
  double start_time_ = 0.0;   // the first Update's time
};

}  // namespace mudcrack

#endif  // MUDCRACK_DRIVER_ETA_ESTIMATE_H_
