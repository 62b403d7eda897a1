// Tests for client_cli/remote_study.cpp: `mudcrack study` against an in-process daemon (fake runner) —
// a calibration submitted from a spec file whose case_file the CLI inlines, followed to its end, its
// fit printed; and the usage refusals of `study submit` — and a tiny speed-vs-error study of the demo
// through a real mudcrackd.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/csv.h"
#include "server.h"
#include "../server/test_support.h"

namespace mudcrack::server {
namespace {

using testing::CommandResult;
using testing::RunCommand;

class RemoteStudyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(Server::BuildAndStart(testing::FakeServerOptions(dir_ / "data", {}, 2), &server_).ok());
    alice_ = testing::NewUser(server_->store(), "alice");
  }
  CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), std::string(MUDCRACK_BIN_DIR) + "/mudcrack");
    args.insert(args.end(), {"--server", "127.0.0.1:" + std::to_string(server_->port()), "--token", alice_});
    return RunCommand(args, dir_.path());
  }

  testing::TempDir dir_;
  std::unique_ptr<Server> server_;
  std::string alice_;
};

TEST_F(RemoteStudyTest, ACalibrationSpecIsSubmittedWithItsCaseFileInlinedFollowedAndItsFitPrinted) {
  std::filesystem::create_directories(dir_ / "spec");
  std::ofstream(dir_ / "spec/column.json") << R"({"preset": "column"})";
  std::ofstream(dir_ / "spec/fit.json") << R"({"name": "cli-fit",
    "parameters": [{"name": "end_h", "field": "stop.end_time_h", "lower": 1, "upper": 3}],
    "experiments": [{"name": "col", "case_file": "column.json", "seeds": 1}],
    "targets": [{"name": "w_end", "experiment": "col", "observable": "summary.final.w_mean_pct", "value": 50, "tolerance": 1}],
    "budget": {"max_evaluations": 2}})";
  CommandResult sub = Cli({"study", "submit", "--calibration", dir_ / "spec/fit.json", "--watch"});
  ASSERT_EQ(sub.code, 0) << sub.out << sub.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(sub.out, m, std::regex(R"(submitted study (\d+) \(calibration, at most 2 evaluations)")))
      << sub.out;
  const std::string id = m[1];
  EXPECT_NE(sub.out.find("SUCCEEDED"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find("best objective"), std::string::npos) << sub.out;
  CommandResult res = Cli({"study", "results", id});
  ASSERT_EQ(res.code, 0) << res.err;
  EXPECT_NE(res.out.find("calibration fit: best e0"), std::string::npos) << res.out;
  EXPECT_NE(res.out.find("end_h"), std::string::npos) << res.out;
  EXPECT_NE(res.out.find("w_end"), std::string::npos) << res.out;
}

TEST_F(RemoteStudyTest, StudySubmitRefusesTwoPlansOrABaseCaseWithACalibration) {
  CommandResult two = Cli({"study", "submit", "demo", "--ensemble", "2", "--sweep", "seed=1,2"});
  EXPECT_EQ(two.code, 2);
  EXPECT_NE(two.err.find("exactly one of"), std::string::npos) << two.err;
  std::ofstream(dir_ / "fit.json") << "{}";
  CommandResult both = Cli({"study", "submit", "demo", "--calibration", dir_ / "fit.json"});
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("give no base case"), std::string::npos) << both.err;
  CommandResult none = Cli({"study", "submit", "--ensemble", "2"});
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("a base case file or preset is required"), std::string::npos) << none.err;
}

TEST_F(RemoteStudyTest, StudySubmitSendsASpeedVsErrorPlanAndTheServerNamesWhatIsMissing) {
  CommandResult none = Cli({"study", "submit", "demo", "--kind", "speed-vs-error"});
  EXPECT_EQ(none.code, 2) << none.out << none.err;
  EXPECT_NE(none.err.find("speed_vs_error.variants"), std::string::npos) << none.err;
  CommandResult same = Cli({"study", "submit", "demo", "--reference", "stop.end_w_pct=150", "--variant",
                            "again:stop.end_w_pct=150.0"});
  EXPECT_EQ(same.code, 2) << same.out << same.err;
  EXPECT_NE(same.err.find("speed_vs_error.variants[0]"), std::string::npos) << same.err;
  EXPECT_NE(same.err.find("same case as speed_vs_error.reference"), std::string::npos) << same.err;
}

// The demo to w = 150 % (past its first macro-crack, a few seconds a run): the reference and two
// variants through a real mudcrackd and its engine, followed with `study submit --watch`, then its
// table with `study results --csv` and as text.
TEST(RemoteStudyDaemon, ATinySpeedVsErrorStudyOfTheDemoGivesEveryRowAnErrorAndAWallTime) {
  testing::TempDir dir;
  testing::Daemon d(MUDCRACK_BIN_DIR, dir.path(), dir / "data");
  const std::string token = d.AddUser("alice");
  std::string why;
  ASSERT_TRUE(d.Start({"--workers", "2", "--cores", "2"}, {}, &why)) << why;
  auto cli = [&](std::vector<std::string> args) {
    args.insert(args.begin(), std::string(MUDCRACK_BIN_DIR) + "/mudcrack");
    args.insert(args.end(), {"--server", "127.0.0.1:" + std::to_string(d.port()), "--token", token});
    return RunCommand(args, dir.path());
  };
  CommandResult sub = cli({"study", "submit", "demo", "--set", "threads=1", "--set", "stop.end_w_pct=150", "--set",
                           "output.png=false", "--set", "output.hdf5=false", "--reference", "coupling.radius_threshold=2e-3",
                           "--variant", "coupling.radius_threshold=8e-3", "--variant", "loose:motion.relax_tolerance=3e-2",
                           "--watch"});
  ASSERT_EQ(sub.code, 0) << sub.out << sub.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(sub.out, m, std::regex(R"(submitted study (\d+) \(speed_vs_error, 3 children)"))) << sub.out;
  const std::string id = m[1];
  CommandResult csv = cli({"study", "results", id, "--csv"});
  ASSERT_EQ(csv.code, 0) << csv.err;
  std::istringstream lines(csv.out);
  std::string line;
  std::vector<std::string> header, cells;
  ASSERT_TRUE(std::getline(lines, line) && SplitCsvLine(line, &header));
  auto column = [&](const std::string& name) {
    for (size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    ADD_FAILURE() << "no column " << name << " in " << line;
    return size_t{0};
  };
  std::vector<size_t> errors;
  for (const char* e : {"e_w_fmc_pp", "e_blocks", "e_cif", "e_mc_ss_rel", "e_mc_sb_rel", "e_wt_pp", "e_topbot_pp"})
    errors.push_back(column(e));
  int rows = 0, references = 0, front = 0;
  std::vector<std::string> labels;
  while (std::getline(lines, line) && SplitCsvLine(line, &cells) && !cells[0].empty()) {
    ++rows;
    ASSERT_EQ(cells.size(), header.size()) << line;
    labels.push_back(cells[column("label")]);
    EXPECT_EQ(cells[column("state")], "SUCCEEDED") << line;
    EXPECT_GT(std::stod(cells[column("cost_s")]), 0.0) << line;  // the run's wall time
    EXPECT_EQ(cells[column("reference_index")], "0") << line;
    for (size_t e : errors) EXPECT_FALSE(cells[e].empty()) << header[e] << " in " << line;
    EXPECT_FALSE(cells[column("score")].empty()) << line;
    if (cells[column("is_reference")] == "1") {
      ++references;
      for (size_t e : errors) EXPECT_EQ(cells[e], "0") << header[e] << " of the reference";
      EXPECT_EQ(cells[column("score")], "0");
    }
    front += cells[column("pareto")] == "1";
  }
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(references, 1);
  EXPECT_GE(front, 1);  // at least the reference's score of 0 or a faster run
  EXPECT_EQ(labels, (std::vector<std::string>{"reference", "coupling.radius_threshold=8e-3", "loose"}));
  CommandResult text = cli({"study", "results", id});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("on the Pareto front of (wall_s, score)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("loose"), std::string::npos) << text.out;
  EXPECT_EQ(d.Stop(), 0);
}

}  // namespace
}  // namespace mudcrack::server
