// mudcrack study submit | list | show | results | cancel: studies on mudcrackd (an ensemble of packing
// seeds, a sweep of field values or a speed-vs-error study of settings against a reference run as child
// jobs, or a calibration whose optimiser the daemon runs, each evaluation's runs its children), with the same --server/--token conventions and exit codes as the
// other remote commands (declarations in remote_parts.h). `show --watch` follows the parent by polling
// (children done, running, failed; a calibration's best objective so far); each child is a job that
// `mudcrack watch` streams.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "display_text.h"
#include "remote_parts.h"

namespace mudcrack::cli {
namespace {

struct StudySubmitFlags {
  ConnectionFlags conn;
  std::string source;
  std::vector<std::string> sets;
  int ensemble = 0;
  int64_t first_seed = -1;
  std::vector<std::string> sweeps;  // "field=v1,v2,…"
  std::string calibration;          // a `mudcrack calibrate` spec file
  std::string kind;                 // speed-vs-error (implied by --variant)
  std::vector<std::string> reference;  // speed-vs-error: the reference's overrides
  std::vector<std::string> variants;   // speed-vs-error: "[NAME:]F=V;F=V"
  std::vector<uint64_t> seeds;         // speed-vs-error: packing seeds
  double at_w = -1.0;                  // speed-vs-error: w* [%] (< 0: at each run's end)
  std::vector<std::string> score_metrics;
  std::string name;
  int priority = 0;
  std::string request_id;
  std::string partition;
  std::string account;
  int time_limit_min = 0;
  int cores_per_run = 0;
  bool watch = false;
  bool json = false;
  bool quiet = false;
};

std::string Counts(const v1::Study& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%d children: %d succeeded, %d failed, %d cancelled, %d running, %d queued",
                s.children_total(), s.children_succeeded(), s.children_failed(), s.children_cancelled(),
                s.children_running(), s.children_queued());
  if (!s.has_calibration()) return buf;
  const v1::CalibrationProgress& c = s.calibration();
  std::string line = std::string(buf) + "; " + std::to_string(c.evaluations()) + " of at most " +
                     std::to_string(c.max_evaluations()) + " evaluations";
  if (c.best_evaluation() >= 0) line += ", best objective " + Fmt("%.6g", c.best_objective()) + " (e" + std::to_string(c.best_evaluation()) + ")";
  if (c.finished()) line += c.error().empty() ? ", stopped: " + c.stop_reason() : ", failed: " + DisplayText(c.error(), 400);
  return line;
}

// A calibration spec file as the daemon takes it: each experiment's case_file (relative to the spec)
// read and inlined as `case`, since mudcrackd reads no client file.
std::string InlinedCalibrationSpec(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) Fail(kRemoteInvalid, "cannot read the calibration spec " + path);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json spec = nlohmann::json::parse(text.str(), nullptr, false);
  if (!spec.is_object()) Fail(kRemoteInvalid, path + ": not a JSON object (a `mudcrack calibrate` spec)");
  if (spec.contains("experiments") && spec["experiments"].is_array()) {
    for (size_t k = 0; k < spec["experiments"].size(); ++k) {
      nlohmann::json& e = spec["experiments"][k];
      if (!e.is_object() || !e.contains("case_file") || !e["case_file"].is_string()) continue;
      const std::filesystem::path file = std::filesystem::path(path).parent_path() / e["case_file"].get<std::string>();
      std::ifstream cf(file, std::ios::binary);
      std::stringstream case_text;
      case_text << cf.rdbuf();
      nlohmann::json c = nlohmann::json::parse(case_text.str(), nullptr, false);
      if (!cf || !c.is_object())
        Fail(kRemoteInvalid, path + ": experiments[" + std::to_string(k) + "].case_file: cannot read " + file.string() +
                                 " as a case file");
      e.erase("case_file");
      e["case"] = c;
    }
  }
  return spec.dump();
}

v1::Study GetStudy(RemoteClient& client, const std::string& id) {
  v1::GetStudyRequest req;
  req.set_study_id(id);
  v1::Study s;
  client.Call(&RemoteClient::Stub::GetStudy, req, &s, "study show " + id);
  return s;
}

// Polls the study until every child ended, printing a line whenever its counts change.
v1::Study WatchStudy(RemoteClient& client, const std::string& id, bool json) {
  std::string last;
  for (;;) {
    v1::Study s = GetStudy(client, id);
    s.clear_children();
    const std::string line = Counts(s);
    if (line != last) {
      if (json) std::printf("%s\n", ToJson(s).c_str());
      else std::printf("study %s %s: %s\n", s.id().c_str(), StateName(s.state()), line.c_str());
      std::fflush(stdout);
      last = line;
    }
    if (IsFinal(s.state())) return s;
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
}

void RunStudySubmit(const StudySubmitFlags& f) {
  v1::SubmitStudyRequest req;
  const bool speed = !f.kind.empty() || !f.variants.empty();
  const int plans = (f.ensemble > 0) + (!f.sweeps.empty()) + (!f.calibration.empty()) + speed;
  if (plans != 1)
    Fail(kRemoteInvalid, "give exactly one of --ensemble N, --sweep FIELD=V1,V2,…, --calibration SPEC or "
                         "--variant [NAME:]FIELD=V;… (a speed-vs-error study)");
  if (!f.calibration.empty()) {
    if (!f.source.empty() || !f.sets.empty())
      Fail(kRemoteInvalid, "--calibration: the spec's experiments name their cases; give no base case or --set");
  } else if (f.source.empty()) {
    Fail(kRemoteInvalid, "a base case file or preset is required (e.g. `mudcrack study submit demo --ensemble 4`)");
  } else if (std::string text; ReadCaseSource(f.source, &text)) {
    req.set_case_json(std::move(text));
  } else {
    req.set_preset(f.source);
  }
  for (const std::string& s : f.sets) req.add_overrides(s);
  if (!f.calibration.empty()) {
    req.mutable_calibration()->set_spec_json(InlinedCalibrationSpec(f.calibration));
  } else if (f.ensemble > 0) {
    req.mutable_ensemble()->set_members(f.ensemble);
    if (f.first_seed >= 0) req.mutable_ensemble()->set_first_seed(static_cast<uint64_t>(f.first_seed));
  } else if (!f.sweeps.empty()) {
    for (const std::string& s : f.sweeps) {
      const size_t eq = s.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
        Fail(kRemoteInvalid, "--sweep takes FIELD=V1,V2,… (e.g. hydraulics.n=1.5,2,2.5; got \"" + s + "\")");
      v1::SweepAxis* axis = req.mutable_sweep()->add_axes();
      axis->set_field(s.substr(0, eq));
      for (size_t at = eq + 1;;) {
        const size_t comma = s.find(',', at);
        axis->add_values(s.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
        if (comma == std::string::npos) break;
        at = comma + 1;
      }
    }
  } else if (f.kind.empty() || f.kind == "speed-vs-error") {
    v1::SpeedVsErrorPlan* p = req.mutable_speed_vs_error();
    for (const std::string& r : f.reference) p->add_reference(r);
    for (const std::string& v : f.variants) {
      v1::SpeedVsErrorVariant* var = p->add_variants();
      // "NAME:F=V;F=V": a name is the text before a ':' that comes before any '='
      const size_t colon = v.find(':'), eq = v.find('=');
      const bool named = colon != std::string::npos && (eq == std::string::npos || colon < eq);
      if (named) var->set_name(v.substr(0, colon));
      std::stringstream sets(named ? v.substr(colon + 1) : v);
      for (std::string item; std::getline(sets, item, ';');)
        if (!item.empty()) var->add_overrides(item);
    }
    for (uint64_t seed : f.seeds) p->add_seeds(seed);
    if (f.at_w >= 0) p->set_at_w_pct(f.at_w);
    for (const std::string& m : f.score_metrics) p->add_score_metrics(m);
  } else {
    Fail(kRemoteInvalid, "--kind: speed-vs-error (ensembles, sweeps and calibrations have their own flags; got \"" +
                             f.kind + "\")");
  }
  // a calibration without --name takes the spec's name (the daemon's default)
  req.set_name(!f.name.empty() ? f.name : f.calibration.empty() ? f.source : "");
  req.set_priority(f.priority);
  req.set_request_id(f.request_id.empty() ? RandomRequestId() : f.request_id);
  v1::SlurmOptions* slurm = req.mutable_slurm();
  slurm->set_partition(f.partition);
  slurm->set_account(f.account);
  slurm->set_time_limit_min(f.time_limit_min);
  slurm->set_cores_per_run(f.cores_per_run);

  RemoteClient client = Connect(f.conn);
  v1::Study study;
  // the request id makes a retry return the same study
  client.Call(&RemoteClient::Stub::SubmitStudy, req, &study, "study submit " + f.source, {.retry_unavailable = true});
  if (f.json) std::printf("%s\n", ToJson(study).c_str());
  else if (f.quiet) std::printf("%s\n", study.id().c_str());
  else if (study.children_size() == 0)  // a calibration: its optimiser submits the children
    std::printf("submitted study %s (%s, at most %d evaluations; `mudcrack study show %s --watch` follows it)\n",
                study.id().c_str(), study.kind().c_str(), study.calibration().max_evaluations(), study.id().c_str());
  else
    std::printf("submitted study %s (%s, %d children: jobs %s … %s)\n", study.id().c_str(), study.kind().c_str(),
                study.children_total(), study.children(0).job().id().c_str(),
                study.children(study.children_size() - 1).job().id().c_str());
  std::fflush(stdout);
  if (!f.watch) return;
  v1::Study final = WatchStudy(client, study.id(), f.json);
  if (int code = ExitForState(final.state()); code != kRemoteOk) throw CLI::RuntimeError(code);
}

void RunStudyList(const ConnectionFlags& conn, bool all, bool json) {
  RemoteClient client = Connect(conn);
  v1::ListStudiesRequest req;
  req.set_all_users(all);
  v1::ListStudiesResponse r;
  client.Call(&RemoteClient::Stub::ListStudies, req, &r, "study list");
  if (json) {
    std::printf("%s\n", ToJson(r).c_str());
    return;
  }
  std::printf("%-6s %-10s %-14s %-10s %-5s %s\n", "ID", "STATE", "KIND", "OWNER", "AGE", "CHILDREN");
  for (const v1::Study& s : r.studies())
    std::printf("%-6s %-10s %-14s %-10s %-5s %s  %s\n", s.id().c_str(), StateName(s.state()), s.kind().c_str(),
                DisplayText(s.owner(), 10).c_str(), Age(s.submit_time_ms()).c_str(), Counts(s).c_str(),
                DisplayText(s.name(), 40).c_str());
}

void RunStudyShow(const ConnectionFlags& conn, const std::string& id, bool json, bool watch) {
  RemoteClient client = Connect(conn);
  if (watch) {
    v1::Study final = WatchStudy(client, id, json);
    if (int code = ExitForState(final.state()); code != kRemoteOk) throw CLI::RuntimeError(code);
    return;
  }
  v1::Study s = GetStudy(client, id);
  if (json) {
    std::printf("%s\n", ToJson(s).c_str());
    return;
  }
  std::printf("study      %s\n", s.id().c_str());
  std::printf("name       %s\n", DisplayText(s.name()).c_str());
  std::printf("owner      %s\n", DisplayText(s.owner()).c_str());
  std::printf("kind       %s  %s\n", s.kind().c_str(), DisplayText(s.plan_json(), 400).c_str());
  std::printf("state      %s%s\n", StateName(s.state()), s.cancel_requested() ? " (cancel requested)" : "");
  std::printf("children   %s\n", Counts(s).c_str());
  std::printf("submitted  %s\n", Time(s.submit_time_ms()).c_str());
  std::printf("%-5s %-6s %-24s %s\n", "#", "JOB", "VARIES", "STATE");
  for (const v1::StudyChild& c : s.children())
    std::printf("%-5d %-6s %-24s %s\n", c.index(), c.job().id().c_str(), DisplayText(c.label(), 24).c_str(),
                JobLine(c.job()).c_str());
}

// A calibration's best point: its parameters, then each target's mean, scatter and seeds there.
void PrintFit(const v1::CalibrationFit& fit) {
  if (fit.parameters_size() == 0) {
    std::printf("calibration: no evaluation yet\n");
    return;
  }
  const v1::CalibrationProgress& p = fit.progress();
  std::printf("calibration %s: best e%d, objective %.6g, after %d evaluations%s\n", p.finished() ? "fit" : "best so far",
              p.best_evaluation(), p.best_objective(), p.evaluations(),
              p.finished() ? (" (" + (p.error().empty() ? p.stop_reason() : "failed: " + DisplayText(p.error(), 400)) + ")").c_str()
                           : "");
  for (const v1::CalibrationFitParameter& q : fit.parameters())
    std::printf("  %-24s %.6g\n", DisplayText(q.name(), 24).c_str(), q.value());
  std::printf("%-20s %12s %10s %12s %10s %8s %9s  %s\n", "target", "value", "tolerance", "mean", "sd", "missing", "residual",
              "seeds");
  for (const v1::CalibrationFitTarget& t : fit.targets()) {
    std::string seeds;
    for (double v : t.seeds()) {
      if (!seeds.empty()) seeds += ' ';
      seeds += std::isfinite(v) ? Fmt("%.6g", v) : std::string("na");
    }
    std::printf("%-20s %12.6g %10.4g %12.6g %10.4g %8d %9.4g  %s\n", DisplayText(t.name(), 20).c_str(), t.value(),
                t.tolerance(), t.mean(), t.sd(), t.missing(), t.residual(), seeds.c_str());
  }
  std::printf("\n");
}

// A speed-vs-error study's rows: each child's wall time, score and errors against its reference, the
// Pareto front marked.
void PrintSpeedErrors(const v1::GetStudyResultsResponse& r) {
  auto cell = [](double v) { return std::isnan(v) ? std::string("na") : std::isinf(v) ? std::string("inf") : Fmt("%.4g", v); };
  std::printf("%-4s %-36s %-10s %9s %9s %6s", "#", "setting", "state", "wall_s", "score", "front");
  for (const v1::StudyErrorMetric& m : r.error_metrics()) std::printf(" %12s", m.name().c_str());
  std::printf("\n");
  for (const v1::StudyResultRow& row : r.rows()) {
    std::printf("%-4d %-36s %-10s %9s %9s %6s", row.index(), DisplayText(row.label(), 36).c_str(), StateName(row.state()),
                cell(row.cost_s()).c_str(), cell(row.score()).c_str(), row.pareto() ? "*" : "");
    for (int k = 0; k < r.error_metrics_size(); ++k)
      std::printf(" %12s", k < row.errors_size() ? cell(row.errors(k)).c_str() : "");
    std::printf("\n");
  }
  std::string scored, tolerances;
  for (const v1::StudyErrorMetric& m : r.error_metrics()) {
    tolerances += (tolerances.empty() ? "" : ", ") + m.name() + " " + Fmt("%g", m.tolerance());
    if (m.scored()) scored += (scored.empty() ? "" : ", ") + m.name();
  }
  std::printf("score = max over %s of error ÷ tolerance (%s); inf: failed or w* not reached; "
              "* on the Pareto front of (wall_s, score)\n\n",
              scored.c_str(), tolerances.c_str());
}

void RunStudyResults(const ConnectionFlags& conn, const std::string& id, bool csv, bool json, const std::string& out) {
  RemoteClient client = Connect(conn);
  v1::GetStudyResultsRequest req;
  req.set_study_id(id);
  v1::GetStudyResultsResponse r;
  client.Call(&RemoteClient::Stub::GetStudyResults, req, &r, "study results " + id);
  if (!out.empty()) {
    std::ofstream file(out, std::ios::binary | std::ios::trunc);
    file << r.csv();
    if (!file) Fail(kRemoteInvalid, "cannot write " + out);
    std::fprintf(stderr, "wrote %s (%d rows)\n", out.c_str(), r.rows_size());
    return;
  }
  if (json) {
    std::printf("%s\n", ToJson(r).c_str());
    return;
  }
  if (csv) {
    std::fputs(r.csv().c_str(), stdout);
    return;
  }
  std::printf("study %s (%s) %s: %s\n", r.study().id().c_str(), r.study().kind().c_str(), StateName(r.study().state()),
              Counts(r.study()).c_str());
  if (r.has_fit()) PrintFit(r.fit());
  if (r.error_metrics_size() > 0) PrintSpeedErrors(r);
  std::printf("%-28s %5s %14s %14s %14s %14s\n", "metric", "n", "mean", "stddev", "min", "max");
  for (const v1::StudyMetricStats& m : r.stats()) {
    if (m.n() == 0) {
      std::printf("%-28s %5d\n", m.metric().c_str(), m.n());
      continue;
    }
    std::printf("%-28s %5d %14.6g %14.6g %14.6g %14.6g\n", m.metric().c_str(), m.n(), m.mean(), m.stddev(), m.min(),
                m.max());
  }
  std::printf("(per-child table: --csv, or --out FILE.csv)\n");
}

void RunStudyCancel(const ConnectionFlags& conn, const std::string& id) {
  RemoteClient client = Connect(conn);
  v1::CancelStudyRequest req;
  req.set_study_id(id);
  v1::Study s;
  client.Call(&RemoteClient::Stub::CancelStudy, req, &s, "study cancel " + id);
  std::printf("study %s: cancel requested (%s)\n", s.id().c_str(), Counts(s).c_str());
}

}  // namespace

void AddStudyCommands(CLI::App& app) {
  CLI::App* study = app.add_subcommand("study", "Studies on mudcrackd: an ensemble, a sweep, a speed-vs-error study or a "
                                                "calibration run as child jobs")
                        ->require_subcommand(1);

  auto f = std::make_shared<StudySubmitFlags>();
  CLI::App* s = study->add_subcommand("submit", "Submit a study over a base case file or preset (prints the study id)");
  s->add_option("case", f->source, "base case: a case file (protobuf JSON) or preset name (not with --calibration)");
  s->add_option("--set", f->sets, "override a field of the base case: dotted.path=value (repeatable)")->allow_extra_args(false);
  s->add_option("--ensemble", f->ensemble, "an ensemble of N packing seeds (seed, seed + 1, …)");
  s->add_option("--first-seed", f->first_seed, "the ensemble's first seed (default: the base case's)");
  s->add_option("--sweep", f->sweeps, "sweep FIELD over values: FIELD=V1,V2,… (repeatable: a grid)")->allow_extra_args(false);
  s->add_option("--calibration", f->calibration,
                "a calibration: a `mudcrack calibrate` spec file (docs/calibration.md), run by the daemon");
  s->add_option("--kind", f->kind, "speed-vs-error (implied by --variant)");
  s->add_option("--variant", f->variants,
                "speed-vs-error: a setting compared with the reference, [NAME:]FIELD=V;FIELD=V (repeatable)")
      ->allow_extra_args(false);
  s->add_option("--reference", f->reference, "speed-vs-error: FIELD=V making the reference (repeatable; default the base case)")
      ->allow_extra_args(false);
  s->add_option("--seeds", f->seeds, "speed-vs-error: packing seeds, every setting at each (S1,S2,…)")->delimiter(',');
  s->add_option("--at-w", f->at_w, "speed-vs-error: compare CIF, micro-cracks and top/bottom w at mean w = PCT [%] "
                                   "(default: at each run's end)");
  s->add_option("--score-metrics", f->score_metrics, "speed-vs-error: the errors the score takes (M1,M2,…; default all)")
      ->delimiter(',');
  s->add_option("--name", f->name, "label for the study (default: the case or preset)");
  s->add_option("--priority", f->priority, "-10 … 10, every child's")->capture_default_str();
  s->add_option("--request-id", f->request_id, "idempotency key: resubmitting it returns the same study");
  s->add_option("--partition", f->partition, "Slurm executor: one of the daemon's partitions");
  s->add_option("--account", f->account, "Slurm executor: one of the daemon's accounts");
  s->add_option("--time-limit-min", f->time_limit_min, "Slurm executor: per-child time limit [min], at most the daemon's");
  s->add_option("--cores-per-run", f->cores_per_run, "Slurm executor: cores per child, at most the daemon's");
  s->add_flag("--watch,-w", f->watch, "then follow the study until every child ended (exit code from its state)");
  s->add_flag("--json", f->json, "print the study as JSON");
  s->add_flag("--quiet,-q", f->quiet, "print only the study id");
  AddConnectionFlags(s, &f->conn);
  s->callback([f] { RunStudySubmit(*f); });

  auto list_conn = std::make_shared<ConnectionFlags>();
  auto list_all = std::make_shared<bool>(false);
  auto list_json = std::make_shared<bool>(false);
  CLI::App* l = study->add_subcommand("list", "List your studies, newest first");
  l->add_flag("--all", *list_all, "every user's studies (admins)");
  l->add_flag("--json", *list_json, "print the list as JSON");
  AddConnectionFlags(l, list_conn.get());
  l->callback([list_conn, list_all, list_json] { RunStudyList(*list_conn, *list_all, *list_json); });

  auto show_conn = std::make_shared<ConnectionFlags>();
  auto show_id = std::make_shared<std::string>();
  auto show_json = std::make_shared<bool>(false);
  auto show_watch = std::make_shared<bool>(false);
  CLI::App* sh = study->add_subcommand("show", "Show a study: its state, its children's counts and each child");
  sh->add_option("study", *show_id, "study id")->required();
  sh->add_flag("--json", *show_json, "print the study as JSON");
  sh->add_flag("--watch,-w", *show_watch, "follow it until every child ended, a line per change");
  AddConnectionFlags(sh, show_conn.get());
  sh->callback([show_conn, show_id, show_json, show_watch] { RunStudyShow(*show_conn, *show_id, *show_json, *show_watch); });

  auto res_conn = std::make_shared<ConnectionFlags>();
  auto res_id = std::make_shared<std::string>();
  auto res_csv = std::make_shared<bool>(false);
  auto res_json = std::make_shared<bool>(false);
  auto res_out = std::make_shared<std::string>();
  CLI::App* r = study->add_subcommand("results", "A study's results: mean and spread per figure, the per-child table as CSV");
  r->add_option("study", *res_id, "study id")->required();
  r->add_flag("--csv", *res_csv, "print the per-child table (then mean/stddev/min/max/n rows) as CSV");
  r->add_flag("--json", *res_json, "print rows and statistics as JSON");
  r->add_option("--out", *res_out, "write the CSV table to this file");
  AddConnectionFlags(r, res_conn.get());
  r->callback([res_conn, res_id, res_csv, res_json, res_out] {
    RunStudyResults(*res_conn, *res_id, *res_csv, *res_json, *res_out);
  });

  auto cancel_conn = std::make_shared<ConnectionFlags>();
  auto cancel_id = std::make_shared<std::string>();
  CLI::App* c = study->add_subcommand("cancel", "Cancel a study: every child that has not ended");
  c->add_option("study", *cancel_id, "study id")->required();
  AddConnectionFlags(c, cancel_conn.get());
  c->callback([cancel_conn, cancel_id] { RunStudyCancel(*cancel_conn, *cancel_id); });
}

}  // namespace mudcrack::cli
