// A study's state, results table, statistics and CSV (see study_results.h).
#include "study_results.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include "io/csv.h"
#include "study_speed_error.h"

namespace mudcrack::server {

StudyCounts CountChildren(const std::vector<JobRecord>& children, bool cancel_requested) {
  StudyCounts c;
  for (const JobRecord& j : children) {
    switch (j.state) {
      case JobState::kQueued: ++c.queued; break;
      case JobState::kRunning: ++c.running; break;
      case JobState::kSucceeded: ++c.succeeded; break;
      case JobState::kFailed: ++c.failed; break;
      case JobState::kCancelled: ++c.cancelled; break;
    }
  }
  const int total = static_cast<int>(children.size());
  if (c.queued + c.running > 0) {
    c.state = c.queued == total ? JobState::kQueued : JobState::kRunning;
  } else if (cancel_requested) {
    c.state = JobState::kCancelled;
  } else {
    c.state = c.failed + c.cancelled > 0 ? JobState::kFailed : JobState::kSucceeded;
  }
  return c;
}

const std::vector<StudyMetric>& StudyMetrics() {
  static const std::vector<StudyMetric> metrics = {
      {"time_h", "/final/time_h"},
      {"w_mean_pct", "/final/w_mean_pct"},
      {"blocks", "/final/blocks"},
      {"cif", "/final/cif"},
      {"microcracks_soil_soil", "/microcracks/soil_soil"},
      {"microcracks_soil_boundary", "/microcracks/soil_boundary"},
      {"first_crack_time_h", "/first_break/soil_soil/time_h"},
      {"first_crack_w_mean_pct", "/first_break/soil_soil/w_mean_pct"},
      {"first_macro_crack_time_h", "/first_macro_crack/time_h"},
      {"first_macro_crack_w_mean_pct", "/first_macro_crack/w_mean_pct"},
      {"particles", "/particles/total"},
      {"mechanical_steps", "/steps/mechanical"},
      {"wall_s", "/wall_seconds"},
  };
  return metrics;
}

bool ReadSummaryFigures(const std::string& summary_json, std::vector<double>* values) {
  nlohmann::json j = nlohmann::json::parse(summary_json, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("format")) return false;
  values->clear();
  for (const StudyMetric& m : StudyMetrics()) {
    const nlohmann::json::json_pointer p(m.json_pointer);
    double v = std::numeric_limits<double>::quiet_NaN();
    if (j.contains(p) && j.at(p).is_number()) v = j.at(p).get<double>();
    values->push_back(v);
  }
  return true;
}

void AggregateStudy(StudyTable* table) {
  const size_t n_metrics = StudyMetrics().size();
  table->stats.assign(n_metrics, MetricStats{});
  for (size_t m = 0; m < n_metrics; ++m) {
    MetricStats& s = table->stats[m];
    double sum = 0.0;
    for (const StudyRow& r : table->rows) {
      if (r.job.state != JobState::kSucceeded || !r.has_summary || !std::isfinite(r.values[m])) continue;
      const double v = r.values[m];
      if (s.n == 0) s.min = s.max = v;
      s.min = std::min(s.min, v);
      s.max = std::max(s.max, v);
      sum += v;
      ++s.n;
    }
    if (s.n == 0) continue;
    s.mean = sum / s.n;
    double ss = 0.0;
    for (const StudyRow& r : table->rows)
      if (r.job.state == JobState::kSucceeded && r.has_summary && std::isfinite(r.values[m]))
        ss += (r.values[m] - s.mean) * (r.values[m] - s.mean);
    s.stddev = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  }
}

namespace {

// A speed-vs-error cell: an error or score may be infinite (a milestone in one run only, a failed run).
std::string ErrorCell(double v) { return std::isinf(v) ? (v > 0 ? "inf" : "-inf") : CsvNumber(v); }

}  // namespace

std::string StudyCsv(const StudyTable& table) {
  const size_t n_errors = table.speed_vs_error ? SpeedErrorMetrics().size() : 0;
  std::string out = "index,job_id,label,state";
  for (const StudyMetric& m : StudyMetrics()) out += std::string(",") + m.column;
  if (table.speed_vs_error) {
    out += ",reference_index,is_reference,cost_s";
    for (const SpeedErrorMetric& e : SpeedErrorMetrics()) out += std::string(",") + e.name;
    out += ",score,pareto";
  }
  out += "\n";
  for (const StudyRow& r : table.rows) {
    out.append(std::to_string(r.job.study_index)).append(",").append(std::to_string(r.job.id)).append(",");
    out.append(CsvText(r.job.study_label, CsvQuoting::kWhenNeeded)).append(",").append(JobStateName(r.job.state));
    for (size_t m = 0; m < StudyMetrics().size(); ++m) {
      out.push_back(',');
      if (r.has_summary) out.append(CsvNumber(r.values[m]));
    }
    if (table.speed_vs_error) {
      out.append(",").append(std::to_string(r.reference_index)).append(r.is_reference ? ",1," : ",0,");
      out.append(CsvNumber(r.cost_s));
      for (size_t e = 0; e < n_errors; ++e) out.append(",").append(e < r.errors.size() ? ErrorCell(r.errors[e]) : "");
      out.append(",").append(ErrorCell(r.score)).append(r.pareto ? ",1" : ",0");
    }
    out.push_back('\n');
  }
  const char* names[] = {"mean", "stddev", "min", "max", "n"};
  for (int k = 0; k < 5; ++k) {
    out.append(",,,").append(names[k]);
    for (const MetricStats& s : table.stats) {
      const double v = k == 0 ? s.mean : k == 1 ? s.stddev : k == 2 ? s.min : k == 3 ? s.max : s.n;
      out.push_back(',');
      if (s.n > 0 || k == 4) out.append(CsvNumber(v));
    }
    out.append(table.speed_vs_error ? std::string(n_errors + 5, ',') : "");
    out.push_back('\n');
  }
  return out;
}

}  // namespace mudcrack::server
