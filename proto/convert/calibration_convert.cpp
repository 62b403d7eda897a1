// ResolveCalibration: a calibration spec file checked against mudcrack.v1.Calibration, its defaults
// filled in, each experiment's case resolved, then ValidateCalibration over the whole.
#include "calibration_convert.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "case_convert.h"
#include "case_json_schema.h"
#include "mudcrack/v1/calibration.pb.h"

namespace mudcrack {
namespace {

using json = nlohmann::json;

constexpr int kDefaultMaxEvaluations = 20;
constexpr double kDefaultInitialStep = 0.25;
constexpr size_t kMaxCaseFileBytes = 16u << 20;

double Get(const json& j, const char* key, double fallback) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}
std::string Text(const json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

bool ReadCaseFile(const std::filesystem::path& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  return text->size() <= kMaxCaseFileBytes;
}

void ResolveExperiment(const json& e, const std::string& at, const std::string& spec_dir, CalibrationExperiment* out,
                       std::vector<FieldViolation>* problems) {
  out->name = Text(e, "name");
  out->seeds = static_cast<int>(Get(e, "seeds", 0));
  if (out->seeds == 0) out->seeds = 1;
  const double first = Get(e, "first_seed", 0);
  out->first_seed = first > 0 ? static_cast<uint64_t>(first) : 1;
  std::vector<std::string> sets;
  if (e.contains("set"))
    for (const json& s : e["set"]) sets.push_back(s.get<std::string>());
  const bool has_case = e.contains("case"), has_file = !Text(e, "case_file").empty();
  if (has_case == has_file) {
    problems->push_back({at + ".case", "give exactly one of case (a case object, e.g. {\"preset\": \"sr1\"}) and case_file"});
    return;
  }
  std::string text;
  std::string where = at + ".case";
  if (has_file) {
    const std::filesystem::path file = std::filesystem::path(spec_dir) / Text(e, "case_file");
    where = at + ".case_file";
    if (!ReadCaseFile(file, &text)) {
      problems->push_back({where, "cannot read the case file " + file.string()});
      return;
    }
  } else {
    text = e["case"].dump();
  }
  std::vector<FieldViolation> case_problems;
  if (!ResolveCase(text, sets, &out->base, &case_problems).ok())
    for (const FieldViolation& v : case_problems)
      problems->push_back({v.field.empty() ? where : where + "." + v.field, v.description});
}

}  // namespace

Status ResolveCalibration(const std::string& json_text, const std::string& spec_dir, CalibrationSpec* out,
                          std::vector<FieldViolation>* problems) {
  problems->clear();
  json user;
  if (!case_json::ParseText(json_text, &user, problems)) return Status::InvalidArgument(FormatViolations(*problems));
  if (!user.is_object()) {
    problems->push_back({"", "a calibration spec is a JSON object (fields: " +
                                 case_json::FieldNames(v1::Calibration::descriptor()) + ")"});
    return Status::InvalidArgument(FormatViolations(*problems));
  }
  if (!case_json::CheckMessage(v1::Calibration::descriptor(), &user, "", problems))
    return Status::InvalidArgument(FormatViolations(*problems));

  CalibrationSpec spec;
  spec.name = Text(user, "name");
  spec.algorithm = Text(user, "algorithm").empty() ? "sbplx" : Text(user, "algorithm");
  spec.initial_step = Get(user, "initial_step", 0) == 0 ? kDefaultInitialStep : Get(user, "initial_step", 0);
  if (user.contains("parameters"))
    for (const json& p : user["parameters"]) {
      CalibrationParameter q;
      q.name = Text(p, "name");
      q.field = Text(p, "field");
      q.table_scale = Text(p, "table_scale");
      q.lower = Get(p, "lower", 0);
      q.upper = Get(p, "upper", 0);
      q.initial = Get(p, "initial", std::nan(""));
      const std::string scale = Text(p, "scale");
      if (scale == "log") q.scale = ParameterScale::kLog;
      else if (!scale.empty() && scale != "linear")
        problems->push_back({"parameters[" + std::to_string(spec.parameters.size()) + "].scale",
                             "must be one of \"linear\", \"log\" (got \"" + scale + "\")"});
      spec.parameters.push_back(q);
    }
  if (user.contains("experiments"))
    for (const json& e : user["experiments"]) {
      CalibrationExperiment x;
      ResolveExperiment(e, "experiments[" + std::to_string(spec.experiments.size()) + "]", spec_dir, &x, problems);
      spec.experiments.push_back(std::move(x));
    }
  if (user.contains("targets"))
    for (const json& t : user["targets"]) {
      CalibrationTarget q;
      q.name = Text(t, "name");
      q.experiment = Text(t, "experiment");
      q.observable = Text(t, "observable");
      q.value = Get(t, "value", 0);
      q.tolerance = Get(t, "tolerance", 0);
      q.weight = Get(t, "weight", 1.0);
      q.missing_penalty = Get(t, "missing_penalty", 10.0);
      spec.targets.push_back(q);
    }
  if (user.contains("budget")) {
    const json& b = user["budget"];
    spec.budget.max_evaluations = static_cast<int>(Get(b, "max_evaluations", 0));
    spec.budget.max_wall_s = Get(b, "max_wall_s", 0);
    spec.budget.threads = static_cast<int>(Get(b, "threads", 0));
    spec.budget.run_max_wall_s = Get(b, "run_max_wall_s", 0);
  }
  if (spec.budget.max_evaluations == 0) spec.budget.max_evaluations = kDefaultMaxEvaluations;
  spec.source_json = user.dump(2) + "\n";  // canonical: sorted keys, proto field names

  // One pass reports every problem: the spec's own too, except what an experiment whose case did not
  // resolve would add about that case.
  const std::vector<FieldViolation> resolve_problems = *problems;
  auto already = [&](const std::string& field) {
    for (const FieldViolation& r : resolve_problems) {
      const std::string experiment = r.field.substr(0, r.field.find(']') + 1);
      if (!experiment.empty() && field.rfind(experiment + ".case", 0) == 0) return true;
    }
    return false;
  };
  for (FieldViolation& v : ValidateCalibration(spec))
    if (!already(v.field)) problems->push_back(std::move(v));
  if (!problems->empty()) return Status::InvalidArgument(FormatViolations(*problems));
  *out = std::move(spec);
  return Status::Ok();
}

}  // namespace mudcrack
