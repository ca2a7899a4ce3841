// The clamped_beam executable: JSON keys, the paper's default case against the elastica, CSV
// rows, a forced solver failure (exit 3, results kept), and bad options (exit 2).
#include <filesystem>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

TEST(ClampedBeamExecutable, DefaultsReproduceTheConvergenceStudy) {
  const test::CommandResult r = test::RunExecutable("clamped_beam", "--elements 4,32 --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenario"], "clamped_beam");
  EXPECT_EQ(j["reference"]["model"], "elastica");
  EXPECT_EQ(j["input"]["taper"], "II");
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const char* key : {"elements", "tip_position", "tip_displacement", "tip_rotation", "newton_iterations",
                          "load_steps", "seconds", "status"}) {
    EXPECT_TRUE(j["runs"][0].contains(key)) << key;
  }
  EXPECT_EQ(j["runs"][1]["status"], "converged");
  // 1000 N m: the 32-element tip is within 2 % of the elastica, the 4-element one far off.
  EXPECT_LT(j["runs"][1]["relative_error"].get<double>(), 0.02);
  EXPECT_GT(j["runs"][0]["relative_error"].get<double>(), 0.3);
  EXPECT_NEAR(j["runs"][1]["tip_rotation"][2].get<double>(), j["reference"]["tip_rotation"][2].get<double>(), 0.02);
}

TEST(ClampedBeamExecutable, WritesCsvAndTable) {
  const std::string csv = (std::filesystem::temp_directory_path() / "ancfdae_clamped_beam_test.csv").string();
  const test::CommandResult r = test::RunExecutable("clamped_beam", "--elements 2,4 --force 0,10,0 --csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("linear-timoshenko"), std::string::npos) << r.out;
  const std::string text = test::ReadFile(csv);
  EXPECT_EQ(text.rfind("elements,dofs,tip_x", 0), 0u) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  std::filesystem::remove(csv);
}

TEST(ClampedBeamExecutable, SummaryTableHasOneFieldPerColumn) {
  // elements, DOFs, ux, uy, uz, rot, rel. error (3 digits), Newton, time, status: ten fields
  // separated by spaces on every result line (the relative error once ran into the rotation).
  const test::CommandResult r = test::RunExecutable("clamped_beam", "--elements 1,32 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int rows = 0;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::vector<std::string> f{std::istream_iterator<std::string>(fields), std::istream_iterator<std::string>()};
    if (f.size() < 2 || (f[0] != "1" && f[0] != "32")) continue;
    ++rows;
    ASSERT_EQ(f.size(), 10u) << line;
    EXPECT_LE(f[6].size(), 7u) << "relative error to 3 digits: " << line;
    EXPECT_EQ(f[9], "converged") << line;
  }
  EXPECT_EQ(rows, 2) << r.out;
}

TEST(ClampedBeamExecutable, SolverFailureExitsThreeAndKeepsResults) {
  const test::CommandResult r =
      test::RunExecutable("clamped_beam", "--elements 8 --load-steps 1 --max-iterations 1 --json -");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"][0]["status"], "failed");
  EXPECT_NE(j["runs"][0]["message"].get<std::string>().find("KIN_"), std::string::npos);
}

TEST(ClampedBeamExecutable, BadOptionsExitTwoNamingTheOption) {
  struct Case {
    const char* args;
    const char* fragment;
  };
  const Case cases[] = {
      {"--length -1", "length = -1 m"},     {"--taper X", "taper = 'X'"}, {"--elements 0", "elements = 0"},
      {"--moment 1,2", "--moment"},         {"--force 1,x,3", "--force"}, {"--elements 2,a", "--elements"},
      {"--load-steps 0", "load_steps = 0"}, {"--nu 0.7", "nu = 0.7"},
  };
  for (const Case& c : cases) {
    const test::CommandResult r = test::RunExecutable("clamped_beam", c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << " -> " << r.err;
  }
}

TEST(ClampedBeamExecutable, CompressionPastBucklingIsReportedUnstable) {
  // 40 kN along -x on the tapered cantilever, past its buckling load: statics converges to the
  // straight equilibrium, which the run reports unstable (a warning line, "stable": false); the
  // default end moment's equilibrium is stable.
  const test::CommandResult past = test::RunExecutable("clamped_beam", "--elements 8 --force=-40000,0,0 --json -");
  ASSERT_EQ(past.exit_code, 0) << past.err;
  const nlohmann::json j = nlohmann::json::parse(past.out);
  EXPECT_EQ(j["runs"][0]["stable"], false);
  EXPECT_GE(j["runs"][0]["negative_eigenvalues"].get<int>(), 2);
  EXPECT_NE(past.err.find("clamped_beam: warning: 8 elements: the equilibrium is unstable"), std::string::npos)
      << past.err;
  const test::CommandResult moment = test::RunExecutable("clamped_beam", "--elements 4 --json -");
  ASSERT_EQ(moment.exit_code, 0) << moment.err;
  EXPECT_EQ(nlohmann::json::parse(moment.out)["runs"][0]["stable"], true);
  EXPECT_EQ(moment.err.find("warning"), std::string::npos) << moment.err;
}

}  // namespace
}  // namespace ancf
