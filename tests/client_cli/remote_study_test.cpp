// Tests for client_cli/remote_study.cpp: `mudcrack study` against an in-process daemon (fake runner) —
// a calibration submitted from a spec file whose case_file the CLI inlines, followed to its end, its
// fit printed; and the usage refusals of `study submit`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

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

}  // namespace
}  // namespace mudcrack::server
