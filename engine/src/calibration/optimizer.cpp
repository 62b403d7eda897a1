// Minimize over NLopt (libnlopt-cxx-dev, Debian): a well-kept library of derivative-free bounded
// optimisers, so mudcrack writes none of its own. The registry below names the ones a spec may choose
// and why each is there.
//
// The default is Subplex (LN_SBPLX, Rowan 1990): Nelder–Mead simplex searches on subspaces of the
// parameters. A crack milestone is a step function of the material (the first break happens at one
// relaxation or the next), and packing seeds add scatter on top, so a method that fits local models
// (BOBYQA's quadratics, COBYLA's planes) is misled by the steps; a simplex method only compares values,
// copes with discontinuities and noise, honours bounds, and spends one run per step on 2–4 parameters.
#include "calibration/optimizer.h"

#include <cmath>
#include <nlopt.hpp>

namespace mudcrack {
namespace {

struct AlgorithmRow {
  const char* name;
  nlopt::algorithm algorithm;
};

// why: sbplx (default) — simplex on subspaces, robust to steps and noise; neldermead — the classic
// simplex, for comparison; bobyqa — quadratic models, fewest evaluations on a smooth objective;
// cobyla — linear models; direct-l — global and deterministic, for a first survey of a wide box.
const std::vector<AlgorithmRow>& Algorithms() {
  static const std::vector<AlgorithmRow> kRows = {
      {"sbplx", nlopt::LN_SBPLX},   {"neldermead", nlopt::LN_NELDERMEAD}, {"bobyqa", nlopt::LN_BOBYQA},
      {"cobyla", nlopt::LN_COBYLA}, {"direct-l", nlopt::GN_DIRECT_L},
  };
  return kRows;
}

constexpr double kUnitTolerance = 1e-3;  // converged: the step in every unit coordinate below this

}  // namespace

std::vector<std::string> CalibrationAlgorithms() {
  std::vector<std::string> names;
  for (const AlgorithmRow& r : Algorithms()) names.push_back(r.name);
  return names;
}

double FromUnit(const CalibrationParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (u == 0.0) return p.lower;
  if (u == 1.0) return p.upper;
  return p.scale == ParameterScale::kLog ? p.lower * std::pow(p.upper / p.lower, u) : p.lower + u * (p.upper - p.lower);
}

double ToUnit(const CalibrationParameter& p, double x) {
  const double u = p.scale == ParameterScale::kLog ? std::log(x / p.lower) / std::log(p.upper / p.lower)
                                                   : (x - p.lower) / (p.upper - p.lower);
  return std::clamp(u, 0.0, 1.0);
}

std::vector<double> InitialPoint(const CalibrationSpec& spec) {
  std::vector<double> x;
  for (const CalibrationParameter& p : spec.parameters) {
    if (std::isfinite(p.initial)) x.push_back(p.initial);
    else x.push_back(p.scale == ParameterScale::kLog ? std::sqrt(p.lower * p.upper) : 0.5 * (p.lower + p.upper));
  }
  return x;
}

OptimizerStop Minimize(const std::string& algorithm, const std::vector<double>& u0, double initial_step,
                       int max_evaluations, const std::function<double(const std::vector<double>&, bool* stop)>& f,
                       std::string* message) {
  nlopt::algorithm which = nlopt::LN_SBPLX;
  for (const AlgorithmRow& r : Algorithms())
    if (algorithm == r.name) which = r.algorithm;
  const unsigned n = static_cast<unsigned>(u0.size());
  nlopt::opt opt(which, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_maxeval(max_evaluations);
  opt.set_xtol_abs(kUnitTolerance);
  if (which != nlopt::GN_DIRECT_L) opt.set_initial_step(std::vector<double>(n, initial_step));

  struct Context {
    const std::function<double(const std::vector<double>&, bool*)>* f;
    nlopt::opt* opt;
    bool stopped = false;
  } context{&f, &opt};
  opt.set_min_objective(
      [](unsigned, const double* u, double*, void* data) {
        auto* c = static_cast<Context*>(data);
        bool stop = false;
        const double value = (*c->f)(std::vector<double>(u, u + c->opt->get_dimension()), &stop);
        if (stop) {
          c->stopped = true;
          c->opt->force_stop();
        }
        return value;
      },
      &context);

  std::vector<double> u = u0;
  for (double& v : u) v = std::clamp(v, 0.0, 1.0);
  double best = 0.0;
  nlopt::result result = nlopt::FAILURE;
  try {
    result = opt.optimize(u, best);
  } catch (const nlopt::forced_stop&) {
    return OptimizerStop::kStopped;
  } catch (const std::exception& e) {
    if (context.stopped) return OptimizerStop::kStopped;
    *message = e.what();
    return OptimizerStop::kConverged;
  }
  if (context.stopped || result == nlopt::FORCED_STOP) return OptimizerStop::kStopped;
  if (result == nlopt::MAXEVAL_REACHED) return OptimizerStop::kMaxEvaluations;
  return OptimizerStop::kConverged;
}

}  // namespace mudcrack
