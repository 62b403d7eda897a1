// MakeEngineEvaluator: measures a point by running every experiment at every seed with the engine, as
// many runs at once as there are threads (the threads shared among them), each into its own directory,
// and reading each target's observable from the run's summary.json and timeseries.csv
// (MeasurementFromRuns, which the daemon's calibration studies share: server/study_evaluator.cpp).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "calibration/observables.h"
#include "io/case_json.h"
#include "io/file_util.h"
#include "mudcrack/calibration.h"
#include "mudcrack/outputs.h"
#include "mudcrack/simulation.h"

namespace mudcrack {
namespace {

namespace fs = std::filesystem;

struct RunJob {
  size_t experiment = 0;
  uint64_t seed = 1;
  fs::path dir;
};

RunOutputs Failed(std::string why) {
  RunOutputs out;
  out.failure = std::move(why);
  return out;
}

class EngineEvaluator : public Evaluator {
 public:
  EngineEvaluator(const CalibrationSpec& spec, std::string runs_dir, int threads, bool keep_runs,
                  const std::atomic<bool>* cancel)
      : spec_(spec), runs_dir_(std::move(runs_dir)), threads_(threads), keep_runs_(keep_runs), cancel_(cancel) {
    if (threads_ <= 0) threads_ = std::max(1u, std::thread::hardware_concurrency());
  }

  Measurement Measure(const std::vector<double>& x, int index) override {
    const auto start = std::chrono::steady_clock::now();
    char name[16];
    std::snprintf(name, sizeof name, "e%04d", index);
    std::vector<RunJob> jobs;
    for (size_t e = 0; e < spec_.experiments.size(); ++e)
      for (int k = 0; k < spec_.experiments[e].seeds; ++k) {
        const uint64_t seed = spec_.experiments[e].first_seed + static_cast<uint64_t>(k);
        jobs.push_back({e, seed, fs::path(runs_dir_) / name / (spec_.experiments[e].name + "-s" + std::to_string(seed))});
      }
    const int workers = std::max(1, std::min<int>(threads_, static_cast<int>(jobs.size())));
    const int run_threads = std::max(1, threads_ / workers);
    std::vector<RunOutputs> outputs(jobs.size());
    std::atomic<size_t> next{0};
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w)
      pool.emplace_back([&] {
        for (size_t k; (k = next++) < jobs.size();) outputs[k] = Run(jobs[k], x, run_threads);
      });
    for (std::thread& t : pool) t.join();
    for (size_t k = 0; k < jobs.size(); ++k) {
      outputs[k].experiment = jobs[k].experiment;
      outputs[k].seed = jobs[k].seed;
    }
    Measurement m = MeasurementFromRuns(spec_, outputs);
    if (!keep_runs_) fs::remove_all(fs::path(runs_dir_) / name);
    m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return m;
  }

 private:
  // One run, or its outputs read back when its directory already holds this case's finished run.
  RunOutputs Run(const RunJob& job, const std::vector<double>& x, int run_threads) {
    CaseSpec c = CaseAtPoint(spec_, spec_.experiments[job.experiment], x, job.seed);
    c.threads = run_threads;
    c.output.hdf5 = false;  // a calibration reads summary.json and timeseries.csv; the maps stay for a look
    const std::string case_text = CaseToJsonObject(c).dump(2) + "\n";
    RunOutputs out;
    std::error_code ec;
    if (ReadWholeFile((job.dir / "calibration_case.json").string()) == case_text && fs::exists(job.dir / "summary.json")) {
      out.summary = ReadWholeFile((job.dir / "summary.json").string());
      out.timeseries = ReadWholeFile((job.dir / "timeseries.csv").string());
      const nlohmann::json j = nlohmann::json::parse(out.summary, nullptr, false);
      if (j.is_object() && j.value(nlohmann::json::json_pointer("/status/code"), std::string()) == "ok") return out;
    }
    if (cancel_ != nullptr && cancel_->load()) return Failed("cancelled before it started");
    fs::create_directories(job.dir, ec);
    fs::remove(job.dir / "summary.json", ec);
    std::unique_ptr<Simulation> sim;
    if (Status s = Simulation::Create(c, &sim); !s.ok()) return Failed("the case was refused: " + s.ToString());
    std::unique_ptr<RunWriter> writer;
    if (Status s = RunWriter::Create(job.dir.string(), &sim->profile(), &writer); !s.ok())
      return Failed("cannot write its outputs: " + s.ToString());
    {
      std::ofstream f(job.dir / "calibration_case.json");
      f << case_text;
    }
    sim->AddObserver(writer.get());
    std::atomic<bool> finished{false};
    std::thread watcher([&] {  // a cancel reaches a run in flight
      while (!finished.load()) {
        if (cancel_ != nullptr && cancel_->load()) {
          sim->Cancel();
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    });
    const Status ran = sim->Run();
    finished = true;
    watcher.join();
    if (!ran.ok()) return Failed("the run failed: " + ran.ToString());
    if (!writer->status().ok()) return Failed("its outputs could not be written: " + writer->status().ToString());
    out.summary = ReadWholeFile((job.dir / "summary.json").string());
    out.timeseries = ReadWholeFile((job.dir / "timeseries.csv").string());
    return out;
  }

  const CalibrationSpec& spec_;
  std::string runs_dir_;
  int threads_;
  bool keep_runs_;
  const std::atomic<bool>* cancel_;
};

}  // namespace

Measurement MeasurementFromRuns(const CalibrationSpec& spec, const std::vector<RunOutputs>& runs) {
  Measurement m;
  m.per_seed.resize(spec.targets.size());
  for (const RunOutputs& r : runs)
    if (!r.failure.empty())
      m.failures.push_back(spec.experiments[r.experiment].name + " seed " + std::to_string(r.seed) + ": " + r.failure);
  for (size_t t = 0; t < spec.targets.size(); ++t) {
    const CalibrationTarget& target = spec.targets[t];
    Observable o;
    ParseObservable(target.observable, &o);  // validated with the spec
    for (const RunOutputs& r : runs) {
      if (spec.experiments[r.experiment].name != target.experiment) continue;
      std::optional<double> v;
      if (r.failure.empty()) {
        const Status s = ReadObservable(o, r.summary, r.timeseries, &v);
        if (!s.ok() && m.spec_error.empty()) m.spec_error = "targets[" + std::to_string(t) + "].observable: " + s.message();
      }
      m.per_seed[t].push_back(v);
    }
  }
  return m;
}

std::unique_ptr<Evaluator> MakeEngineEvaluator(const CalibrationSpec& spec, std::string runs_dir, int threads,
                                               bool keep_runs, const std::atomic<bool>* cancel) {
  return std::make_unique<EngineEvaluator>(spec, std::move(runs_dir), threads, keep_runs, cancel);
}

}  // namespace mudcrack
