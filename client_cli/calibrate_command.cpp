// `mudcrack calibrate SPEC --out DIR`: reads and validates a calibration spec (every problem with its
// JSON path), then runs it here with the engine (mudcrack/calibration.h), one progress line per
// evaluation. A second invocation with the same spec and directory resumes: what calibration.csv holds
// is replayed, not rerun. SIGINT/SIGTERM stop after cancelling the runs in flight (exit 3).
#include "calibrate_command.h"

#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "calibration_convert.h"
#include "case_convert.h"
#include "mudcrack/calibration.h"
#include "run_commands.h"

namespace mudcrack::cli {
namespace {

std::atomic<bool> g_cancel{false};

void OnSignal(int) {
  if (g_cancel.exchange(true)) std::_Exit(kExitCancelled);  // a second signal quits at once
}

[[noreturn]] void Fail(int code, const std::string& line) {
  std::fprintf(stderr, "mudcrack: %s\n", line.c_str());
  throw CLI::RuntimeError(code);
}

struct CalibrateArgs {
  std::string spec_path;
  std::string out_dir;
  int threads = -1;
  bool fresh = false;
  bool keep_runs = true;
  bool validate_only = false;
  bool quiet = false;
};

CalibrationSpec LoadSpec(const CalibrateArgs& a) {
  std::ifstream in(a.spec_path, std::ios::binary);
  if (!in || std::filesystem::is_directory(a.spec_path)) Fail(kExitUsage, "cannot read the calibration spec " + a.spec_path);
  std::stringstream ss;
  ss << in.rdbuf();
  CalibrationSpec spec;
  std::vector<FieldViolation> problems;
  const std::string dir = std::filesystem::path(a.spec_path).parent_path().string();
  if (!ResolveCalibration(ss.str(), dir.empty() ? "." : dir, &spec, &problems).ok()) {
    for (const FieldViolation& v : problems)
      std::fprintf(stderr, "%s: %s%s\n", a.spec_path.c_str(), v.field.empty() ? "" : (v.field + ": ").c_str(),
                   v.description.c_str());
    Fail(kExitUsage, a.spec_path + ": the calibration spec has " + std::to_string(problems.size()) +
                         (problems.size() == 1 ? " problem" : " problems"));
  }
  if (a.threads >= 0) spec.budget.threads = a.threads;
  return spec;
}

std::string Value(double v) {
  if (!std::isfinite(v)) return "—";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

void PrintEvaluation(const CalibrationSpec& spec, const EvaluationRecord& r, bool replayed, double best) {
  std::string line = "e" + std::to_string(r.index) + (replayed ? " (replayed)" : "") + ": objective " + Value(r.objective) +
                     " (best " + Value(best) + ") at";
  for (size_t k = 0; k < spec.parameters.size(); ++k) line += " " + spec.parameters[k].name + "=" + Value(r.x[k]);
  line += " |";
  for (size_t t = 0; t < spec.targets.size(); ++t) {
    line += " " + spec.targets[t].name + " " + Value(r.mean[t]);
    if (r.missing[t] > 0) line += " (" + std::to_string(r.missing[t]) + " missing)";
  }
  if (!replayed) line += " [" + Value(r.wall_s) + " s]";
  std::printf("%s\n", line.c_str());
  if (!r.failures.empty()) std::printf("  failed runs: %s\n", r.failures.c_str());
  std::fflush(stdout);
}

void RunCalibrate(const CalibrateArgs& a) {
  CalibrationSpec spec = LoadSpec(a);
  if (a.validate_only) {
    std::printf("%s: valid (%zu parameters, %zu experiments, %zu targets)\n", a.spec_path.c_str(), spec.parameters.size(),
                spec.experiments.size(), spec.targets.size());
    return;
  }
  if (a.out_dir.empty()) Fail(kExitUsage, "calibrate needs --out DIR (where calibration.csv and the runs go)");
  g_cancel = false;
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::unique_ptr<Evaluator> evaluator = MakeEngineEvaluator(
      spec, (std::filesystem::path(a.out_dir) / "runs").string(), spec.budget.threads, a.keep_runs, &g_cancel);
  CalibrationOptions options;
  options.out_dir = a.out_dir;
  options.resume = !a.fresh;
  options.cancel = &g_cancel;
  double best = INFINITY;
  options.on_evaluation = [&](const EvaluationRecord& r, bool replayed) {
    best = std::min(best, r.objective);
    if (!a.quiet) PrintEvaluation(spec, r, replayed, best);
  };
  CalibrationOutcome outcome;
  const Status s = RunCalibration(spec, evaluator.get(), options, &outcome);
  if (!s.ok()) Fail(s.code() == Status::Code::kInvalidArgument ? kExitUsage : kExitRunFailed, s.message());
  std::printf("mudcrack: calibration stopped (%s) after %zu evaluations (%d replayed); best e%d, objective %s; "
              "results in %s (calibration.json, calibration.csv, *.svg)\n",
              outcome.stop_reason.c_str(), outcome.evaluations.size(), outcome.replayed,
              outcome.best >= 0 ? outcome.evaluations[outcome.best].index : -1,
              outcome.best >= 0 ? Value(outcome.evaluations[outcome.best].objective).c_str() : "—", a.out_dir.c_str());
  if (outcome.stop_reason == "cancelled")
    Fail(kExitCancelled, "interrupted; the same command resumes from " + a.out_dir + "/calibration.csv");
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* c = app.add_subcommand("calibrate", "Fit case parameters to measured targets (docs/calibration.md)");
  c->add_option("spec", args->spec_path, "Calibration spec (JSON, mudcrack.v1.Calibration)")->required();
  c->add_option("--out,-o", args->out_dir, "Output directory: calibration.csv, calibration.json, plots, runs/");
  c->add_option("--threads,-j", args->threads, "Engine threads in all (0: all cores; default: the spec's budget)")
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--fresh", args->fresh, "Start over instead of resuming from the directory's calibration.csv");
  c->add_flag("!--no-keep-runs", args->keep_runs, "Remove each run's directory once its observables are read");
  c->add_flag("--validate", args->validate_only, "Only check the spec and print every problem");
  c->add_flag("--quiet,-q", args->quiet, "No line per evaluation");
  c->footer("Resume: run the same command again; evaluations in calibration.csv are replayed, not rerun.");
  c->callback([args] { RunCalibrate(*args); });
}

}  // namespace mudcrack::cli
