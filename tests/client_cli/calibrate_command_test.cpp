// Tests for client_cli/calibrate_command.cpp: `mudcrack calibrate` run as a user would, on a coarse bonded
// bar (each run well under a second): a bad spec's problems by path, a calibration that moves the bar's
// strength to its target, and a second invocation that replays instead of rerunning.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace mudcrack {
namespace {

struct Result {
  int code = -1;
  std::string output;
};

Result Mudcrack(const std::string& args) {
  Result r;
  std::FILE* pipe = popen((std::string(MUDCRACK_BIN_DIR "/mudcrack ") + args + " 2>&1 < /dev/null").c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string BarSpec(int max_evaluations) {
  return R"({"name": "bar",
    "parameters": [{"name": "strength", "table_scale": "bond.tensile_strength_kpa", "lower": 0.5, "upper": 4, "initial": 1, "scale": "log"}],
    "experiments": [{"name": "bar", "case": {"preset": "bonded-bar-tension", "resolution": 0.4}, "seeds": 2}],
    "targets": [{"name": "peak_kpa", "experiment": "bar", "observable": "summary.loading.peak_stress_kpa", "value": 80, "tolerance": 2}],
    "budget": {"max_evaluations": )" + std::to_string(max_evaluations) + R"(, "threads": 2}})";
}

class CalibrateCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = ::testing::TempDir() + "mudcrack_calibrate_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ + "/" + name) << text;
    return dir_ + "/" + name;
  }
  std::string dir_;
};

TEST_F(CalibrateCommandTest, ABadSpecPrintsEveryProblemByItsPathAndExits2) {
  const std::string spec = Write("bad.json", R"({"parameters": [{"name": "s", "field": "bond.nope", "lower": 1, "upper": 0}],
    "experiments": [{"name": "bar", "case": {"preset": "no-such-preset"}}], "targets": []})");
  const Result r = Mudcrack("calibrate " + spec + " --validate");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("parameters[0].field: no case field \"bond.nope\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("parameters[0].upper: must be greater than lower"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("experiments[0].case"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("targets: a calibration needs at least one target"), std::string::npos) << r.output;
}

TEST_F(CalibrateCommandTest, WithoutAnOutputDirectoryItSaysSoAndExits2) {
  const Result r = Mudcrack("calibrate " + Write("bar.json", BarSpec(2)));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
}

TEST_F(CalibrateCommandTest, MovesTheBarsStrengthToItsTargetAndResumesByReplaying) {
  const std::string out = dir_ + "/out";
  const Result first = Mudcrack("calibrate " + Write("bar4.json", BarSpec(4)) + " --out " + out);
  ASSERT_EQ(first.code, 0) << first.output;
  EXPECT_EQ(Count(first.output, "(replayed)"), 0u);

  const Result second = Mudcrack("calibrate " + Write("bar8.json", BarSpec(8)) + " --out " + out);
  ASSERT_EQ(second.code, 0) << second.output;
  for (int e = 0; e < 4; ++e)  // the first run's four, from its log (a point the optimiser revisits is not rerun either)
    EXPECT_NE(second.output.find(std::string(1, 'e').append(std::to_string(e)).append(" (replayed)")), std::string::npos)
        << second.output;

  std::ifstream in(out + "/calibration.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& best = j["best"]["targets"][0];
  const nlohmann::json& initial = j["initial"]["targets"][0];
  EXPECT_LT(std::abs(best["mean"].get<double>() - 80.0), std::abs(initial["mean"].get<double>() - 80.0));
  EXPECT_EQ(best["per_seed"].size(), 2u);
  EXPECT_EQ(j["evaluations"].get<int>(), 8);
  EXPECT_GE(j["replayed"].get<int>(), 4);
}

}  // namespace
}  // namespace mudcrack
