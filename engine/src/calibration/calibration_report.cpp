// CalibrationJson and the two plots, from the spec and every evaluation.
#include "calibration/calibration_report.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "calibration/svg_plot.h"

namespace mudcrack {
namespace {

using Json = nlohmann::ordered_json;

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json PointJson(const CalibrationSpec& spec, const EvaluationRecord& r) {
  Json params = Json::object();
  for (size_t k = 0; k < spec.parameters.size(); ++k) params[spec.parameters[k].name] = r.x[k];
  Json targets = Json::array();
  for (size_t t = 0; t < spec.targets.size(); ++t) {
    const CalibrationTarget& target = spec.targets[t];
    Json seeds = Json::array();
    if (t < r.measurement.per_seed.size())
      for (const auto& v : r.measurement.per_seed[t]) seeds.push_back(v ? Json(*v) : Json(nullptr));
    targets.push_back({{"name", target.name},
                       {"experiment", target.experiment},
                       {"observable", target.observable},
                       {"value", target.value},
                       {"tolerance", target.tolerance},
                       {"weight", target.weight},
                       {"mean", Number(r.mean[t])},
                       {"sd", Number(r.sd[t])},
                       {"per_seed", seeds},
                       {"missing_seeds", r.missing[t]},
                       {"residual", r.residual[t]},
                       {"within_tolerance", std::isfinite(r.mean[t]) && r.missing[t] == 0 &&
                                                std::abs(r.mean[t] - target.value) <= target.tolerance}});
  }
  return {{"evaluation", r.index},
          {"objective", r.objective},
          {"parameters", params},
          {"targets", targets},
          {"failures", r.failures}};
}

}  // namespace

std::string CalibrationJson(const CalibrationSpec& spec, const CalibrationOutcome& outcome) {
  double wall = 0.0;
  for (const EvaluationRecord& r : outcome.evaluations) wall += r.wall_s;
  Json params = Json::array();
  for (const CalibrationParameter& p : spec.parameters)
    params.push_back({{"name", p.name},
                      {p.field.empty() ? "table_scale" : "field", p.field.empty() ? p.table_scale : p.field},
                      {"lower", p.lower},
                      {"upper", p.upper},
                      {"scale", p.scale == ParameterScale::kLog ? "log" : "linear"}});
  Json j;
  j["format"] = "mudcrack-calibration-1";
  j["name"] = spec.name;
  j["algorithm"] = spec.algorithm;
  j["stop_reason"] = outcome.stop_reason;
  j["evaluations"] = outcome.evaluations.size();
  j["replayed"] = outcome.replayed;
  j["measuring_wall_s"] = wall;
  j["objective_rule"] =
      "sum over targets of weight * residual^2; residual = mean over seeds of (observable - value) / tolerance, a "
      "seed whose run did not produce the observable counted as missing_penalty tolerances off on the side the "
      "others are off";
  j["parameters"] = params;
  j["best"] = outcome.best >= 0 ? PointJson(spec, outcome.evaluations[outcome.best]) : Json(nullptr);
  j["initial"] = outcome.evaluations.empty() ? Json(nullptr) : PointJson(spec, outcome.evaluations.front());
  j["spec"] = Json::parse(spec.source_json.empty() ? "null" : spec.source_json, nullptr, false);
  return j.dump(2) + "\n";
}

std::string ObjectivePlotSvg(const CalibrationSpec& spec, const CalibrationOutcome& outcome) {
  PlotSeries each{{}, {}, "each evaluation", "#1f77b4", false}, best{{}, {}, "best so far", "#d62728", true};
  double low = INFINITY;
  for (const EvaluationRecord& r : outcome.evaluations) {
    const double y = r.objective > 0 ? std::log10(r.objective) : NAN;
    low = std::min(low, y);
    each.x.push_back(r.index);
    each.y.push_back(y);
    best.x.push_back(r.index);
    best.y.push_back(low);
  }
  PlotPanel p{"objective against evaluation", "evaluation", "log10 objective", false, {each, best}};
  return SvgFigure(spec.name.empty() ? "calibration" : spec.name, {p}, 1, 640, 360);
}

std::string TargetsPlotSvg(const CalibrationSpec& spec, const CalibrationOutcome& outcome) {
  std::vector<PlotPanel> panels;
  for (size_t t = 0; t < spec.targets.size(); ++t)
    for (size_t k = 0; k < spec.parameters.size(); ++k) {
      const CalibrationParameter& p = spec.parameters[k];
      PlotSeries all{{}, {}, "", "#1f77b4", false}, best{{}, {}, "best", "#d62728", false};
      for (const EvaluationRecord& r : outcome.evaluations) {
        all.x.push_back(r.x[k]);
        all.y.push_back(r.mean[t]);
      }
      if (outcome.best >= 0) {
        best.x.push_back(outcome.evaluations[outcome.best].x[k]);
        best.y.push_back(outcome.evaluations[outcome.best].mean[t]);
      }
      PlotPanel panel{spec.targets[t].name, p.name, "mean over seeds", p.scale == ParameterScale::kLog, {all, best}};
      panel.target = spec.targets[t].value;
      panel.tolerance = spec.targets[t].tolerance;
      panels.push_back(panel);
    }
  return SvgFigure((spec.name.empty() ? std::string("calibration") : spec.name) +
                       ": each target against each parameter (band: target ± tolerance)",
                   panels, static_cast<int>(spec.parameters.size()));
}

}  // namespace mudcrack
