// A run's speed-vs-error figures, its errors against its reference, the score and the Pareto front
// (see study_speed_error.h; the definitions are tests/benchmark/study.py's).
#include "study_speed_error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "calibration/observables.h"
#include "io/csv.h"

namespace mudcrack::server {
namespace {

constexpr double kNaN = SpeedRunFigures::kNaN;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The cells of the columns `names` of a CSV table (header line first); a column it lacks is empty.
std::vector<std::vector<std::string>> TextColumns(const std::string& text, const std::vector<std::string>& names) {
  std::vector<std::vector<std::string>> out(names.size());
  std::istringstream lines(text);
  std::string line;
  std::vector<std::string> cells;
  if (!std::getline(lines, line) || !SplitCsvLine(line, &cells)) return out;
  std::vector<int> at(names.size(), -1);
  for (size_t n = 0; n < names.size(); ++n)
    for (size_t c = 0; c < cells.size(); ++c)
      if (cells[c] == names[n]) at[n] = static_cast<int>(c);
  while (std::getline(lines, line)) {
    if (line.empty() || !SplitCsvLine(line, &cells)) continue;
    for (size_t n = 0; n < names.size(); ++n)
      if (at[n] >= 0) out[n].push_back(static_cast<size_t>(at[n]) < cells.size() ? cells[at[n]] : "");
  }
  return out;
}

double Number(const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  return cell.empty() || end != cell.c_str() + cell.size() ? kNaN : v;
}

double JsonNumber(const nlohmann::json& j, const char* pointer) {
  const nlohmann::json::json_pointer p(pointer);
  return j.contains(p) && j.at(p).is_number() ? j.at(p).get<double>() : kNaN;
}

// timeseries.csv's `column` where w_mean_pct first falls to at_w (or in the last row), NaN when never.
double TimeseriesAt(const std::string& timeseries, const char* column, bool has_at_w, double at_w) {
  Observable o;
  o.source = Observable::Source::kTimeseries;
  o.column = column;
  if (has_at_w) {
    o.key = "w_mean_pct";
    o.at = at_w;
  }
  std::optional<double> v;
  if (!ReadObservable(o, "", timeseries, &v).ok() || !v) return kNaN;
  return *v;
}

// np.interp: linear in x (increasing), clamped to the end values outside it.
double Interp(double x, const std::vector<double>& xs, const std::vector<double>& ys) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const size_t k = static_cast<size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  const double f = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
  return ys[k - 1] + f * (ys[k] - ys[k - 1]);
}

double AbsDiff(double a, double b, bool missing_is_inf = false) {
  if (std::isnan(a) && std::isnan(b)) return missing_is_inf ? 0.0 : kNaN;
  if (std::isnan(a) || std::isnan(b)) return missing_is_inf ? kInf : kNaN;
  return std::fabs(a - b);
}

double RelDiff(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  if (b == 0.0) return a == 0.0 ? 0.0 : kInf;
  return std::fabs(a - b) / b;
}

// The largest of the values that are not NaN; NaN when all are.
double NanMax(std::initializer_list<double> values) {
  double m = kNaN;
  for (double v : values)
    if (!std::isnan(v) && (std::isnan(m) || v > m)) m = v;
  return m;
}

// max |w_mean(t) − w_mean_ref(t)| at the reference's sample times up to the shorter run's end.
double WtMaxDeviation(const SpeedRunFigures& run, const SpeedRunFigures& ref) {
  if (run.time_h.size() < 2 || ref.time_h.size() < 2) return kNaN;
  const double t_end = std::min(run.time_h.back(), ref.time_h.back());
  double m = kNaN;
  for (size_t k = 0; k < ref.time_h.size() && ref.time_h[k] <= t_end + 1e-12; ++k) {
    const double d = std::fabs(Interp(ref.time_h[k], run.time_h, run.w_mean_pct) - ref.w_mean_pct[k]);
    m = NanMax({m, d});
  }
  return m;
}

}  // namespace

const std::vector<SpeedErrorMetric>& SpeedErrorMetrics() {
  static const std::vector<SpeedErrorMetric> metrics = {
      {"e_w_fmc_pp", 3.0, "|Δ| of the mean w at the first macro-crack [pp]"},
      {"e_blocks", 1.0, "|Δ| of the final block count"},
      {"e_cif", 0.02, "|Δ| of the crack intensity factor at w*"},
      {"e_mc_ss_rel", 0.25, "relative |Δ| of the broken fraction of soil–soil bonds at w*"},
      {"e_mc_sb_rel", 0.25, "relative |Δ| of the broken fraction of soil–boundary bonds at w*"},
      {"e_wt_pp", 1.0, "max |Δ w_mean(t)| over the common time span [pp]"},
      {"e_topbot_pp", 2.0, "max of |Δ w_top|, |Δ w_bottom| at w* [pp]"},
  };
  return metrics;
}

int SpeedErrorMetricIndex(const std::string& name) {
  const std::vector<SpeedErrorMetric>& m = SpeedErrorMetrics();
  for (size_t k = 0; k < m.size(); ++k)
    if (name == m[k].name) return static_cast<int>(k);
  return -1;
}

std::string SpeedErrorMetricNames() {
  std::string out;
  for (const SpeedErrorMetric& m : SpeedErrorMetrics()) out += (out.empty() ? "" : ", ") + std::string(m.name);
  return out;
}

SpeedRunFigures ReadSpeedRunFigures(const RunOutputText& run, bool has_at_w, double at_w_pct) {
  SpeedRunFigures f;
  const nlohmann::json s = nlohmann::json::parse(run.summary, nullptr, false);
  if (s.is_object()) {
    f.ok = s.contains("status") && s["status"].is_object() && s["status"].value("code", "") == "ok";
    f.cost_s = JsonNumber(s, "/wall_seconds");
    f.w_fmc_pct = JsonNumber(s, "/first_macro_crack/w_mean_pct");
    f.blocks = JsonNumber(s, "/blocks/final");
  }
  f.cif = TimeseriesAt(run.timeseries, "cif", has_at_w, at_w_pct);
  f.w_top_pct = TimeseriesAt(run.timeseries, "w_top_pct", has_at_w, at_w_pct);
  f.w_bottom_pct = TimeseriesAt(run.timeseries, "w_bottom_pct", has_at_w, at_w_pct);
  const bool reached = !std::isnan(TimeseriesAt(run.timeseries, "time_h", has_at_w, at_w_pct));
  f.ok = f.ok && reached;

  double broken_ss = kNaN, broken_sb = kNaN;
  if (!has_at_w) {
    if (s.is_object()) {
      broken_ss = JsonNumber(s, "/microcracks/soil_soil");
      broken_sb = JsonNumber(s, "/microcracks/soil_boundary");
    }
  } else if (reached) {
    const auto ev = TextColumns(run.events, {"type", "w_mean_pct"});
    if (!ev[0].empty() || run.events.rfind("time_h", 0) == 0) {
      broken_ss = broken_sb = 0.0;
      for (size_t k = 0; k < ev[0].size() && k < ev[1].size(); ++k) {
        if (!(Number(ev[1][k]) >= at_w_pct)) continue;
        if (ev[0][k] == "soil-soil") broken_ss += 1.0;
        if (ev[0][k] == "soil-boundary") broken_sb += 1.0;
      }
    }
  }
  if (s.is_object()) {
    const double ss = JsonNumber(s, "/bonds/soil_soil"), sb = JsonNumber(s, "/bonds/soil_boundary");
    f.mc_ss_frac = ss > 0 ? broken_ss / ss : kNaN;
    f.mc_sb_frac = sb > 0 ? broken_sb / sb : kNaN;
  }

  const auto ts = TextColumns(run.timeseries, {"time_h", "w_mean_pct"});
  for (size_t k = 0; k < ts[0].size() && k < ts[1].size(); ++k) {
    const double t = Number(ts[0][k]), w = Number(ts[1][k]);
    if (std::isnan(t) || std::isnan(w) || (!f.time_h.empty() && t < f.time_h.back())) continue;
    f.time_h.push_back(t);
    f.w_mean_pct.push_back(w);
  }
  return f;
}

double ChildCost(double summary_wall_s, int attempts, double job_wall_s) {
  if (attempts > 1 && std::isfinite(job_wall_s) && job_wall_s > 0.0 && !(job_wall_s <= summary_wall_s)) return job_wall_s;
  return summary_wall_s;
}

std::vector<double> SpeedErrors(const SpeedRunFigures& run, const SpeedRunFigures& ref) {
  return {AbsDiff(run.w_fmc_pct, ref.w_fmc_pct, true),
          AbsDiff(run.blocks, ref.blocks),
          AbsDiff(run.cif, ref.cif),
          RelDiff(run.mc_ss_frac, ref.mc_ss_frac),
          RelDiff(run.mc_sb_frac, ref.mc_sb_frac),
          WtMaxDeviation(run, ref),
          NanMax({AbsDiff(run.w_top_pct, ref.w_top_pct), AbsDiff(run.w_bottom_pct, ref.w_bottom_pct)})};
}

double SpeedScore(bool ok, const std::vector<double>& errors, const std::vector<bool>& scored) {
  if (!ok) return kInf;
  const std::vector<SpeedErrorMetric>& m = SpeedErrorMetrics();
  double score = kNaN;
  for (size_t k = 0; k < m.size() && k < errors.size(); ++k)
    if (k >= scored.size() || scored[k]) score = NanMax({score, errors[k] / m[k].tolerance});
  return score;
}

std::vector<bool> ParetoFront(const std::vector<double>& cost, const std::vector<double>& score) {
  const size_t n = std::min(cost.size(), score.size());
  std::vector<bool> front(cost.size(), false);
  auto usable = [&](size_t k) { return std::isfinite(cost[k]) && std::isfinite(score[k]); };
  for (size_t p = 0; p < n; ++p) {
    if (!usable(p)) continue;
    bool dominated = false;
    for (size_t q = 0; q < n && !dominated; ++q)
      dominated = q != p && usable(q) && cost[q] <= cost[p] && score[q] <= score[p] &&
                  (cost[q] < cost[p] || score[q] < score[p]);
    front[p] = !dominated;
  }
  return front;
}

void FillSpeedErrors(const std::vector<int>& reference_index, const std::vector<SpeedRunFigures>& figures,
                     const std::vector<bool>& has_figures, const std::vector<bool>& scored, StudyTable* table) {
  table->speed_vs_error = true;
  table->scored = scored;
  std::vector<double> cost, score;
  for (size_t k = 0; k < table->rows.size(); ++k) {
    StudyRow& row = table->rows[k];
    const int ref = k < reference_index.size() ? reference_index[k] : -1;
    row.reference_index = ref;
    row.is_reference = ref == static_cast<int>(k);
    const bool mine = k < has_figures.size() && has_figures[k];
    const bool theirs = ref >= 0 && static_cast<size_t>(ref) < has_figures.size() && has_figures[ref];
    row.errors.assign(SpeedErrorMetrics().size(), kNaN);
    row.cost_s = mine ? figures[k].cost_s : kNaN;
    if (!mine) {
      row.score = kInf;
    } else if (!theirs) {
      row.score = kNaN;
    } else {
      row.errors = SpeedErrors(figures[k], figures[ref]);
      row.score = SpeedScore(figures[k].ok, row.errors, scored);
    }
    cost.push_back(row.cost_s);
    score.push_back(row.score);
  }
  const std::vector<bool> front = ParetoFront(cost, score);
  for (size_t k = 0; k < table->rows.size(); ++k) table->rows[k].pareto = front[k];
}

}  // namespace mudcrack::server
