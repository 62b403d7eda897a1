// The stand-alone runner: list and print presets, validate a case, and run one in this process with
// the run writer and a progress bar; SIGINT/SIGTERM cancel the run cleanly through Simulation::Cancel.
#include "run_commands.h"

#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "case_convert.h"
#include "display_text.h"
#include "mudcrack/case.h"
#include "mudcrack/case_fields.h"
#include "mudcrack/outputs.h"
#include "mudcrack/scene.h"
#include "mudcrack/simulation.h"
#include "progress_bar.h"

namespace mudcrack::cli {
namespace {

constexpr size_t kMaxCaseBytes = 16u << 20;  // the largest case text ResolveCase accepts

[[noreturn]] void Fail(int code, const std::string& line) {
  std::fprintf(stderr, "mudcrack: %s\n", line.c_str());
  throw CLI::RuntimeError(code);
}

std::string PresetNames() {
  std::string names;
  for (const PresetInfo& p : Presets()) names += (names.empty() ? "" : ", ") + std::string(p.name);
  return names;
}

bool Exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

bool IsDirectory(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Reads a case file, at most one byte more than ResolveCase accepts (so /dev/zero cannot fill memory);
// fails (exit 2) when it cannot be read or is over that limit.
std::string ReadCaseFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(kExitUsage, "cannot read the case file " + path);
  const size_t limit = kMaxCaseBytes + 1;
  std::string text;
  char buf[65536];
  while (text.size() < limit) {
    in.read(buf, static_cast<std::streamsize>(std::min(sizeof buf, limit - text.size())));
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (!in) break;
  }
  if (in.bad()) Fail(kExitUsage, "cannot read the case file " + path);
  if (text.size() > kMaxCaseBytes) {  // say the limit, and the file's size where it has one (not /dev/zero)
    struct stat st {};
    const bool sized = stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
    Fail(kExitUsage, "the case file " + path + (sized ? " is " + std::to_string(st.st_size) + " bytes," : " is") +
                         " over the 16 MiB limit (" + std::to_string(kMaxCaseBytes) + " bytes)");
  }
  return text;
}

// The case named on the command line: a case file when one exists at `arg`, otherwise a preset name.
// Problems go to *problems; the status says what failed.
Status LoadCase(const std::string& arg, const std::vector<std::string>& overrides, CaseSpec* c,
                std::vector<FieldViolation>* problems) {
  if (IsDirectory(arg)) Fail(kExitUsage, arg + " is a directory, not a case file");
  if (Exists(arg)) return ResolveCase(ReadCaseFile(arg), overrides, c, problems);
  const bool looks_like_file = arg.find('/') != std::string::npos || arg.find('.') != std::string::npos;
  if (looks_like_file) Fail(kExitUsage, "no case file " + arg + " (and no preset of that name)");
  const Status s = ResolvePreset(arg, overrides, c, problems);
  if (s.code() == Status::Code::kNotFound)
    Fail(kExitUsage, "no case file or preset named \"" + arg + "\"; presets: " + PresetNames());
  return s;
}

}  // namespace

// Each problem on its own line, escaped and bounded (DisplayText: a value may hold anything).
void PrintProblems(std::FILE* out, const std::string& source, const std::vector<FieldViolation>& problems) {
  for (const FieldViolation& v : problems) {
    const std::string description = DisplayText(v.description);
    if (v.field.empty()) std::fprintf(out, "%s: %s\n", DisplayText(source).c_str(), description.c_str());
    else
      std::fprintf(out, "%s: %s: %s\n", DisplayText(source).c_str(), DisplayText(v.field).c_str(), description.c_str());
  }
}

namespace {

std::string CountProblems(size_t n) { return std::to_string(n) + (n == 1 ? " problem" : " problems"); }

// Resolves and validates the case; prints every problem and fails with exit 2 when there is one.
CaseSpec ResolvedValidCase(const std::string& arg, const std::vector<std::string>& overrides, std::FILE* out) {
  CaseSpec c;
  std::vector<FieldViolation> problems;
  const Status s = LoadCase(arg, overrides, &c, &problems);
  if (!s.ok()) {
    if (problems.empty()) problems.push_back({"", s.message()});
    PrintProblems(out, arg, problems);
    Fail(kExitUsage, arg + ": the case has " + CountProblems(problems.size()));
  }
  problems = ValidateCase(c);
  if (!problems.empty()) {
    PrintProblems(out, arg, problems);
    Fail(kExitUsage, arg + ": the case is invalid (" + CountProblems(problems.size()) + ")");
  }
  return c;
}

// Blocks SIGINT and SIGTERM in this thread and every thread started after it (the engine's OpenMP
// workers included) and waits for them on its own thread: the first cancels the watched simulation,
// a second exits at once.
class InterruptWatcher {
 public:
  InterruptWatcher() {
    sigemptyset(&signals_);
    sigaddset(&signals_, SIGINT);
    sigaddset(&signals_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals_, &previous_);
    thread_ = std::thread([this] { Wait(); });
  }
  ~InterruptWatcher() {
    done_ = true;
    thread_.join();
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  InterruptWatcher(const InterruptWatcher&) = delete;
  InterruptWatcher& operator=(const InterruptWatcher&) = delete;

  void Watch(Simulation* sim) {
    std::lock_guard<std::mutex> lock(mu_);
    sim_ = sim;
    if (sim_ != nullptr && interrupts_ > 0) sim_->Cancel();
  }
  bool interrupted() const { return interrupts_ > 0; }

 private:
  void Wait() {
    const timespec poll{0, 100'000'000};
    while (!done_) {
      const int sig = sigtimedwait(&signals_, nullptr, &poll);
      if (sig < 0) continue;
      if (++interrupts_ == 1) {
        std::fprintf(stderr, "\nmudcrack: %s: stopping the run at the next step (again to quit at once)\n",
                     sig == SIGINT ? "interrupted" : "terminated");
        std::lock_guard<std::mutex> lock(mu_);
        if (sim_ != nullptr) sim_->Cancel();
      } else {
        std::fprintf(stderr, "mudcrack: interrupted again: quitting without finishing the outputs\n");
        std::_Exit(kExitCancelled);
      }
    }
  }

  sigset_t signals_{}, previous_{};
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::atomic<int> interrupts_{0};
  std::mutex mu_;
  Simulation* sim_ = nullptr;
};

void RunPresets() {
  size_t width = 0;
  for (const PresetInfo& p : Presets()) width = std::max(width, std::string(p.name).size());
  for (const PresetInfo& p : Presets()) std::printf("%-*s  %s\n", static_cast<int>(width), p.name, p.description);
}

void RunPreset(const std::string& name, const std::vector<std::string>& overrides) {
  CaseSpec c;
  std::vector<FieldViolation> problems;
  const Status s = ResolvePreset(name, overrides, &c, &problems);
  if (s.code() == Status::Code::kNotFound) Fail(kExitUsage, "unknown preset \"" + name + "\"; presets: " + PresetNames());
  if (!s.ok()) {
    PrintProblems(stderr, name, problems);
    Fail(kExitUsage, name + ": the overrides could not be applied (" + CountProblems(problems.size()) + ")");
  }
  std::printf("%s", CaseToJson(c).c_str());
}

void RunValidate(const std::string& arg, const std::vector<std::string>& overrides) {
  const CaseSpec c = ResolvedValidCase(arg, overrides, stdout);
  std::printf("%s: valid (%s scene%s)\n", arg.c_str(), c.scene.c_str(),
              c.preset.empty() ? "" : (", from preset " + c.preset).c_str());
}

struct RunArgs {
  std::string case_arg;
  std::string out_dir;
  int threads = -1;  // −1: as the case says
  std::vector<std::string> overrides;
  bool quiet = false;
};

void RunRun(const RunArgs& a) {
  std::vector<std::string> overrides = a.overrides;
  if (a.threads >= 0) overrides.push_back("threads=" + std::to_string(a.threads));
  const CaseSpec c = ResolvedValidCase(a.case_arg, overrides, stderr);

  InterruptWatcher interrupts;  // before the engine starts any thread
  std::unique_ptr<Simulation> sim;
  const Status created = Simulation::Create(c, &sim);
  if (!created.ok()) {
    if (created.code() == Status::Code::kInvalidArgument)
      Fail(kExitUsage, a.case_arg + ": the case was refused: " + created.message());
    Fail(kExitRunFailed, a.case_arg + ": the scene could not be built: " + created.ToString());
  }
  if (interrupts.interrupted()) Fail(kExitCancelled, "interrupted before the run started; nothing was written");

  RunOutputOptions options;
  options.case_json = CaseToJson(c);
  std::unique_ptr<RunWriter> writer;
  const Status opened = RunWriter::Create(a.out_dir, &sim->profile(), &writer, options);
  if (!opened.ok()) Fail(kExitRunFailed, "cannot write the results: " + opened.ToString());
  {
    std::ofstream case_file(a.out_dir + "/case.json");
    case_file << options.case_json;
  }
  ProgressBar progress(stdout, isatty(fileno(stdout)) == 1);
  sim->AddObserver(writer.get());
  if (!a.quiet) sim->AddObserver(&progress);

  interrupts.Watch(sim.get());
  const Status ran = sim->Run();
  interrupts.Watch(nullptr);

  if (ran.code() == Status::Code::kCancelled || (interrupts.interrupted() && !ran.ok()))
    Fail(kExitCancelled, "cancelled: " + ran.message() + " (partial results in " + a.out_dir + ")");
  if (!ran.ok()) Fail(kExitRunFailed, "the run failed: " + ran.ToString() + " (partial results in " + a.out_dir + ")");
  if (!writer->status().ok())
    Fail(kExitOutputsFailed, "the run finished but some outputs could not be written: " + writer->status().ToString());
  if (StopCriterionReached(sim->model(), sim->state()) == "max_wall_s") {
    std::printf("mudcrack: stopped by the wall-time limit (stop.max_wall_s = %g s) at t = %.2f h; results so far in %s\n",
                c.stop.max_wall_s, sim->state().time / 3600.0, a.out_dir.c_str());
    return;
  }
  std::printf("mudcrack: done; results in %s\n", a.out_dir.c_str());
}

}  // namespace

const char* ExitCodesHelp() {
  return "Exit codes:\n"
         "  0  success\n"
         "  1  the run failed (unstable integration, engine or I/O error)\n"
         "  2  invalid input or usage: a case with problems, an unknown preset, command or option\n"
         "  3  cancelled or interrupted: Ctrl-C (SIGINT) or SIGTERM stops a run at the next step and\n"
         "     writes the results so far; a second one quits at once\n"
         "  4  the run finished but some outputs could not be written (see summary.json)\n";
}

void AddRunCommands(CLI::App& app) {
  CLI::App* presets = app.add_subcommand("presets", "List the presets (named, complete cases) with a description");
  presets->callback([] { RunPresets(); });

  CLI::App* reference = app.add_subcommand(
      "case-reference", "Print the case-file reference (docs/case-file.md): every field, its unit, range and default");
  reference->callback([] { std::fputs(CaseReferenceMarkdown().c_str(), stdout); });

  auto preset_name = std::make_shared<std::string>();
  auto preset_sets = std::make_shared<std::vector<std::string>>();
  CLI::App* preset = app.add_subcommand("preset", "Print a preset as a complete case file (protobuf JSON)");
  preset->add_option("name", *preset_name, "Preset name (see `mudcrack presets`)")->required();
  preset->add_option("--set", *preset_sets, "Override a field: dotted.path=value (repeatable)")
      ->allow_extra_args(false);
  preset->callback([preset_name, preset_sets] { RunPreset(*preset_name, *preset_sets); });

  auto validate_case = std::make_shared<std::string>();
  auto validate_sets = std::make_shared<std::vector<std::string>>();
  CLI::App* validate = app.add_subcommand(
      "validate", "Check a case file (or preset) and print every problem with its field path and allowed range");
  validate->add_option("case", *validate_case, "Case file (JSON) or preset name")->required();
  validate->add_option("--set", *validate_sets, "Override a field: dotted.path=value (repeatable)")
      ->allow_extra_args(false);
  validate->callback([validate_case, validate_sets] { RunValidate(*validate_case, *validate_sets); });

  auto run_args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Run a case here, writing its results to a directory");
  run->add_option("case", run_args->case_arg, "Case file (JSON) or preset name")->required();
  run->add_option("--out,-o", run_args->out_dir, "Results directory (made if needed)")->required();
  run->add_option("--threads,-j", run_args->threads, "Engine threads (0: all cores; default: the case's)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--set", run_args->overrides, "Override a field: dotted.path=value (repeatable)")
      ->allow_extra_args(false);
  run->add_flag("--quiet,-q", run_args->quiet, "No progress output");
  run->footer("Progress goes to stdout: one redrawn line on a terminal, plain lines otherwise.");
  run->callback([run_args] { RunRun(*run_args); });
}

}  // namespace mudcrack::cli
