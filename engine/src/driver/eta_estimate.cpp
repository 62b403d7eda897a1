// EtaEstimator: a drying run's wall time left from its recent pace (contract in eta_estimate.h).
#include "driver/eta_estimate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mudcrack {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The time b ≥ a at which ∫_a^b f = amount > 0, for f ≥ 0 piecewise linear and held constant beyond its
// ends (infinity when the integral never gets there).
double TimeToIntegral(const Table& f, double a, double amount) {
  const double tail = f.y.back();  // f beyond its last abscissa
  double lo = a;
  double done = 0.0;
  for (double x : f.x) {
    if (x <= lo) continue;
    const double piece = f.Integral(lo, x);
    if (done + piece >= amount) {
      double hi = x;  // ∫_a^t f is non-decreasing in t: bisect within [lo, hi]
      for (int k = 0; k < 200 && hi - lo > 1e-9 * std::max(1.0, hi); ++k) {
        const double mid = 0.5 * (lo + hi);
        if (done + f.Integral(lo, mid) >= amount) {
          hi = mid;
        } else {
          done += f.Integral(lo, mid);
          lo = mid;
        }
      }
      return hi;
    }
    done += piece;
    lo = x;
  }
  return tail > 0.0 ? lo + (amount - done) / tail : kInfinity;
}

}  // namespace

double EtaEstimator::Update(double time, double w_mean, double wall) {
  if (points_.empty()) start_time_ = time;
  points_.push_back({time, w_mean, wall});
  const double cutoff = start_time_ + 0.5 * (time - start_time_);
  while (points_.size() > 2 && points_[1].time <= cutoff) points_.pop_front();
  const Point& then = points_.front();
  const double span = time - then.time;
  if (!(span > 0.0)) return -1.0;
  const double wall_per_time = (wall - then.wall) / span;

  const CouplingParams& c = m_.coupling;
  double time_left = kInfinity;
  if (c.end_time > 0.0) time_left = std::min(time_left, std::max(0.0, c.end_time - time));
  if (c.end_w > 0.0) time_left = std::min(time_left, w_mean <= c.end_w ? 0.0 : TimeToWater(c.end_w));
  double eta = std::isfinite(time_left) ? time_left * std::max(0.0, wall_per_time) : kInfinity;
  if (c.max_wall > 0.0) eta = std::min(eta, std::max(0.0, c.max_wall - wall));
  return std::isfinite(eta) ? eta : -1.0;
}

double EtaEstimator::TimeToWater(double end_w) const {
  if (points_.size() < 2) return kInfinity;
  const Point& then = points_.front();
  const Point& now = points_.back();
  const double lost = then.w - now.w;  // w lost over the window
  const double need = now.w - end_w;   // w still to lose
  if (need <= 0.0) return 0.0;
  if (!(lost > 0.0)) return kInfinity;
  const EvaporationParams& e = m_.evaporation;
  if (e.enabled && !e.rate.empty()) {
    const double demand = e.rate.Integral(then.time, now.time);  // [m] over the window
    if (demand > 0.0) return TimeToIntegral(e.rate, now.time, need * demand / lost) - now.time;
  }
  return need * (now.time - then.time) / lost;  // no schedule: the recent rate held
}

}  // namespace mudcrack
