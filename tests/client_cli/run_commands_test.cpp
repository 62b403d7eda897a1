// Tests for client_cli/run_commands.cpp and client_cli/main.cpp: the built mudcrack binary, run as a
// user would, checked by its exit codes, its output and the files it writes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "../terminal_child.h"
#include "case_convert.h"
#include "mudcrack/scene.h"

extern char** environ;

namespace mudcrack {
namespace {

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr together
};

class RunCommandsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = ::testing::TempDir() + "mudcrack_cli_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  static std::string Binary() { return MUDCRACK_BIN_DIR "/mudcrack"; }

  // Runs `mudcrack <args>` through the shell, stdout not a terminal.
  static Result Run(const std::string& args) {
    Result r;
    const std::string command = Binary() + " " + args + " 2>&1 < /dev/null";
    std::FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) return r;
    char buf[4096];
    size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
    const int status = pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
  }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }

  static std::string Read(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  static bool Exists(const std::string& path) {
    struct stat st {};
    return stat(path.c_str(), &st) == 0;
  }

  std::string dir_;
};

TEST_F(RunCommandsTest, HelpExitsZeroAndListsTheCommandsAndExitCodes) {
  const Result r = Run("--help");
  EXPECT_EQ(r.code, 0) << r.output;
  for (const char* word : {"presets", "preset", "validate", "run", "Exit codes", "cancelled"})
    EXPECT_NE(r.output.find(word), std::string::npos) << word << " not in:\n" << r.output;
}

TEST_F(RunCommandsTest, SubcommandHelpExitsZero) {
  const Result r = Run("run --help");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--set"), std::string::npos) << r.output;
}

TEST_F(RunCommandsTest, NoCommandIsAUsageError) { EXPECT_EQ(Run("").code, 2); }

TEST_F(RunCommandsTest, AnUnknownCommandExitsTwo) {
  const Result r = Run("frobnicate");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("frobnicate"), std::string::npos) << r.output;
}

TEST_F(RunCommandsTest, AnUnknownOptionOrAMissingArgumentExitsTwo) {
  EXPECT_EQ(Run("validate --bogus x").code, 2);
  EXPECT_EQ(Run("run demo").code, 2);  // --out is required
  EXPECT_EQ(Run("run demo --out " + dir_ + "/o --threads -3").code, 2);
}

TEST_F(RunCommandsTest, PresetsListsEveryPresetWithItsDescription) {
  const Result r = Run("presets");
  EXPECT_EQ(r.code, 0) << r.output;
  ASSERT_FALSE(Presets().empty());
  for (const PresetInfo& p : Presets()) {
    EXPECT_NE(r.output.find(p.name), std::string::npos) << p.name;
    EXPECT_NE(r.output.find(p.description), std::string::npos) << p.description;
  }
}

TEST_F(RunCommandsTest, PresetPrintsACompleteCaseThatResolvesToThePreset) {
  const std::string name = Presets().front().name;
  const Result r = Run("preset " + name);
  ASSERT_EQ(r.code, 0) << r.output;
  CaseSpec printed, expected;
  ASSERT_TRUE(ResolveCase(r.output, {}, &printed).ok()) << r.output;
  ASSERT_TRUE(ResolvePreset(name, {}, &expected).ok());
  EXPECT_EQ(CaseToJson(printed), CaseToJson(expected));
}

TEST_F(RunCommandsTest, PresetAppliesSetOverrides) {
  const Result r = Run("preset " + std::string(Presets().front().name) + " --set soil.w0_pct=123.5 --set threads=3");
  ASSERT_EQ(r.code, 0) << r.output;
  CaseSpec c;
  ASSERT_TRUE(ResolveCase(r.output, {}, &c).ok());
  EXPECT_EQ(c.soil.w0_pct, 123.5);
  EXPECT_EQ(c.threads, 3);
}

TEST_F(RunCommandsTest, AnUnknownPresetExitsTwoAndListsThePresets) {
  const Result r = Run("preset no-such-preset");
  EXPECT_EQ(r.code, 2) << r.output;
  for (const PresetInfo& p : Presets()) EXPECT_NE(r.output.find(p.name), std::string::npos) << r.output;
}

TEST_F(RunCommandsTest, ValidateAcceptsAValidCaseFileAndAPreset) {
  CaseSpec c;
  ASSERT_TRUE(ResolvePreset(Presets().front().name, {}, &c).ok());
  const std::string path = Write("good.json", CaseToJson(c));
  Result r = Run("validate " + path);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("valid"), std::string::npos) << r.output;
  r = Run("validate " + std::string(Presets().front().name));
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST_F(RunCommandsTest, ValidateReportsEveryInvalidFieldWithItsPathAndRange) {
  const std::string path = Write("bad.json", std::string("{\"preset\": \"") + Presets().front().name + R"(",
      "hydraulics": {"n": 0.9, "alpha_unit": "1/Pa"},
      "geometry": {"dimension": 4},
      "bond": {"softening_um": {"x": [10, 5], "y": [1, 2]}, "tan_friction": 1.5},
      "threads": -1,
      "stop": {"end_time_h": -1}})");
  const Result r = Run("validate " + path);
  EXPECT_EQ(r.code, 2) << r.output;
  for (const char* text : {"hydraulics.n: must be in (1, 20]", "hydraulics.alpha_unit", "geometry.dimension",
                           "bond.softening_um.x[1]", "bond.tan_friction", "threads", "stop.end_time_h",
                           "7 problems"})
    EXPECT_NE(r.output.find(text), std::string::npos) << text << " not in:\n" << r.output;
}

TEST_F(RunCommandsTest, ValidateReportsSchemaProblemsByPath) {
  const std::string path = Write("schema.json", R"({"hydraulics": {"nn": 1}, "soil": {"w0_pct": "wet"}, "x": 1})");
  const Result r = Run("validate " + path);
  EXPECT_EQ(r.code, 2) << r.output;
  for (const char* text : {"hydraulics.nn: unknown field", "soil.w0_pct: expects a finite number", "x: unknown field"})
    EXPECT_NE(r.output.find(text), std::string::npos) << text << " not in:\n" << r.output;
}

TEST_F(RunCommandsTest, ValidateReportsMalformedJsonWithItsLine) {
  const std::string path = Write("broken.json", "{\n  \"soil\": {\n    \"w0_pct\": 120,,\n  }\n}\n");
  const Result r = Run("validate " + path);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("line 3"), std::string::npos) << r.output;
}

TEST_F(RunCommandsTest, ValidateOfAMissingFileOrADirectoryExitsTwo) {
  EXPECT_EQ(Run("validate " + dir_ + "/none.json").code, 2);
  EXPECT_EQ(Run("validate " + dir_).code, 2);
}

TEST_F(RunCommandsTest, ValidateRefusesAnEndlessFileWithoutReadingItAll) {
  const Result r = Run("validate /dev/zero");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("over the 16 MiB limit (16777216 bytes)"), std::string::npos) << r.output;
}

TEST_F(RunCommandsTest, ValidateOfA64MegabyteFileSaysItsSizeAndTheLimit) {
  const std::string path = dir_ + "/huge.json";
  const int fd = open(path.c_str(), O_CREAT | O_WRONLY, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(ftruncate(fd, 64 << 20), 0);  // sparse: 64 MiB of zero bytes, nothing written
  close(fd);
  const Result r = Run("validate " + path);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is 67108864 bytes, over the 16 MiB limit (16777216 bytes)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("16777217"), std::string::npos) << "the count is the file's, not what was read: " << r.output;
}

TEST_F(RunCommandsTest, ValidateAppliesSetOverridesAndReportsBadOnes) {
  const std::string name = Presets().front().name;
  Result r = Run("validate " + name + " --set hydraulics.n=0.5");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("hydraulics.n"), std::string::npos) << r.output;
  r = Run("validate " + name + " --set hydraulics.nn=1.3");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("hydraulics.nn: unknown field"), std::string::npos) << r.output;
  r = Run("validate " + name + " --set=hydraulics.n=1.3");
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST_F(RunCommandsTest, RunOfAnInvalidCaseExitsTwoAndWritesNothing) {
  const std::string out = dir_ + "/never";
  const Result r = Run("run " + std::string(Presets().front().name) + " --out " + out + " --set geometry.dimension=5");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("geometry.dimension"), std::string::npos) << r.output;
  EXPECT_FALSE(Exists(out));
}

TEST_F(RunCommandsTest, RunOfAnUnknownCaseExitsTwo) {
  EXPECT_EQ(Run("run no-such-thing --out " + dir_ + "/o").code, 2);
  EXPECT_EQ(Run("run " + dir_ + "/missing.json --out " + dir_ + "/o").code, 2);
}

TEST_F(RunCommandsTest, RunIntoADirectoryThatCannotBeMadeExitsOne) {
  const Result r = Run("run column --out /dev/null/results");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("/dev/null/results"), std::string::npos) << r.output;
}

TEST_F(RunCommandsTest, RunOfATinyPresetSucceedsAndWritesItsResults) {
  const std::string out = dir_ + "/column";
  const Result r = Run("run column --out " + out + " --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* file : {"summary.json", "timeseries.csv", "events.csv", "case.json"})
    EXPECT_TRUE(Exists(out + "/" + file)) << file;
  // not a terminal: plain progress lines, no redraws
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
  EXPECT_NE(r.output.find("final: t 10.00 h"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("done"), std::string::npos) << r.output;
  // the case written beside the results is the case that ran, --threads included
  CaseSpec ran, expected;
  ASSERT_TRUE(ResolveCase(Read(out + "/case.json"), {}, &ran).ok());
  ASSERT_TRUE(ResolvePreset("column", {"threads=1"}, &expected).ok());
  EXPECT_EQ(CaseToJson(ran), CaseToJson(expected));
}

TEST_F(RunCommandsTest, RunOfACaseFileWithOverridesSucceeds) {
  CaseSpec c;
  ASSERT_TRUE(ResolvePreset("column", {}, &c).ok());
  const std::string path = Write("column.json", CaseToJson(c));
  const std::string out = dir_ + "/short";
  const Result r = Run("run " + path + " --out " + out + " --set stop.end_time_h=2 -q");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("final:"), std::string::npos) << r.output;  // -q: no progress
  EXPECT_NE(Read(out + "/timeseries.csv").find("\n2,"), std::string::npos) << Read(out + "/timeseries.csv");
}

TEST_F(RunCommandsTest, OnATerminalTheProgressIsOneLineRedrawnInPlace) {
  // a pseudo-terminal 100 columns wide as the run's stdout and stderr
  int master = -1;
  const pid_t pid = testing::SpawnOnTerminal({Binary(), "run", "column", "--out", dir_ + "/tty"}, 100, {}, &master);
  ASSERT_GT(pid, 0);
  const std::string output = testing::ReadUntilClosed(master);
  close(master);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;
  EXPECT_NE(output.find("\r["), std::string::npos) << output;       // redrawn from the line start
  EXPECT_NE(output.find("\033[K"), std::string::npos) << output;    // the rest of the old line cleared
  EXPECT_NE(output.find("] 100% ETA"), std::string::npos) << output;
  EXPECT_EQ(output.find("final:"), std::string::npos) << output;    // no plain lines
  for (size_t start = 0, end = 0; (end = output.find('\r', start)) != std::string::npos; start = end + 1) {
    const size_t next = output.find_first_of("\r\n", end + 1);
    const std::string line = output.substr(end + 1, next == std::string::npos ? std::string::npos : next - end - 1);
    if (line.rfind("[", 0) == 0) {
      EXPECT_LE(line.size(), 99u + 3u) << line;  // fits, plus the clear sequence
    }
  }
}

// A small drying strip (about 50 soil particles), quick to build.
constexpr const char* kSmallDrying =
    "demo --threads 2 --set geometry.length_mm=12 --set geometry.width_mm=6 --set geometry.height_mm=2.5 "
    "--set output.sample_every_h=0.01 --set output.hdf5=false --set output.png=false";

// Starts a long run, waits for its first progress line, sends `sig`; expects exit 3 and a summary.
void ExpectSignalCancelsTheRun(const std::string& dir, int sig) {
  const std::string out = dir + "/interrupted";
  const std::string log = dir + "/run.log";
  const std::string command = "exec " + std::string(MUDCRACK_BIN_DIR) + "/mudcrack run " + kSmallDrying + " --out " +
                              out + " --set stop.end_time_h=1000 > " + log + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool started = false;
  while (!started && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::ifstream in(log);
    std::ostringstream text;
    text << in.rdbuf();
    started = text.str().find("t 0.00 h") != std::string::npos;
  }
  ASSERT_TRUE(started) << "no progress line within 120 s";
  ASSERT_EQ(kill(pid, sig), 0);
  int status = 0;
  pid_t done = 0;
  while ((done = waitpid(pid, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    FAIL() << "the run did not stop after the signal";
  }
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  ASSERT_TRUE(WIFEXITED(status)) << text.str();
  EXPECT_EQ(WEXITSTATUS(status), 3) << text.str();
  EXPECT_NE(text.str().find("cancelled"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("micro-cracks"), std::string::npos) << text.str();  // plain progress lines
  struct stat st {};
  EXPECT_EQ(stat((out + "/summary.json").c_str(), &st), 0) << "no summary after the cancel";
}

TEST_F(RunCommandsTest, ARunCutShortByItsWallTimeLimitSaysSoNotDone) {
  const std::string out = dir_ + "/walled";
  // no end time or end w: on a fast box the small demo reached its preset's end w within 0.5 s
  const Result r = Run(std::string("run ") + kSmallDrying + " --out " + out +
                       " --set stop.end_time_h=0 --set stop.end_w_pct=0 --set stop.max_wall_s=0.5 -q");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("stopped by the wall-time limit (stop.max_wall_s = 0.5 s)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("done;"), std::string::npos) << r.output;
  EXPECT_NE(Read(out + "/summary.json").find("\"stopped_by\": \"max_wall_s\""), std::string::npos);
}

TEST_F(RunCommandsTest, InterruptStopsARunCleanlyWithExitThree) { ExpectSignalCancelsTheRun(dir_, SIGINT); }

TEST_F(RunCommandsTest, TerminateStopsARunCleanlyWithExitThree) { ExpectSignalCancelsTheRun(dir_, SIGTERM); }

}  // namespace
}  // namespace mudcrack
