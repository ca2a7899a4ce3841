// The pendulum executable: JSON keys, CSV columns, both integrator families, a forced failure
// (exit 3 with the CSV rows so far kept) and bad options (exit 2).
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

TEST(PendulumExecutable, GeneralizedAlphaRunWritesJsonAndCsv) {
  const std::string csv = (std::filesystem::temp_directory_path() / "ancfdae_pendulum_test.csv").string();
  const test::CommandResult r =
      test::RunExecutable("pendulum", "--integrator generalized-alpha --t-end 0.5 --json - --csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenario"], "pendulum");
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["input"]["integrator"], "generalized-alpha");
  EXPECT_EQ(j["stats"]["steps"], 500);
  for (const char* key : {"input", "stats", "final", "energy_drift_relative", "max_constraint_violation"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_LT(j["energy_drift_relative"].get<double>(), 1e-3);
  EXPECT_NEAR(j["final"]["t"].get<double>(), 0.5, 1e-12);
  const std::string text = test::ReadFile(csv);
  EXPECT_EQ(text.rfind("t,tip_x,tip_y,tip_z,angle,kinetic,potential,elastic,total_energy,phi_max,phi_dot_max\n", 0),
            0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 52);  // header + t = 0, 0.01, ..., 0.5
  // At t = 0.5 s the chord angle is close to the rigid pendulum's 1.500989 rad.
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  const double angle =
      std::stod(last.substr(last.find(',', last.find(',', last.find(',', last.find(',') + 1) + 1) + 1) + 1));
  EXPECT_NEAR(angle, 1.500989, 1e-3) << last;
  std::filesystem::remove(csv);
}

TEST(PendulumExecutable, IdaRunOnAFlexibleBeamSucceeds) {
  const test::CommandResult r = test::RunExecutable("pendulum", "--E 2.1e8 --elements 4 --t-end 0.2 --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["input"]["integrator"], "ida");
  EXPECT_GT(j["stats"]["steps"].get<long>(), 0);
  EXPECT_LT(j["max_constraint_violation"]["position"].get<double>(), 1e-8);
}

TEST(PendulumExecutable, NewtonFailureExitsThreeAndKeepsTheRows) {
  const std::string csv = (std::filesystem::temp_directory_path() / "ancfdae_pendulum_fail.csv").string();
  const test::CommandResult r = test::RunExecutable(
      "pendulum",
      "--integrator generalized-alpha --dt 0.02 --max-iterations 6 --output-dt 0.02 --t-end 1 --csv " + csv);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("failed"), std::string::npos) << r.out;
  const std::string text = test::ReadFile(csv);
  EXPECT_GE(std::count(text.begin(), text.end(), '\n'), 2);  // header and at least t = 0
  EXPECT_EQ(text.find("nan"), std::string::npos);
  std::filesystem::remove(csv);
}

TEST(PendulumExecutable, OptionsTheIntegratorIgnoresAreNamedInOneWarning) {
  // Valid values for the other integrator: the run succeeds, one warning names them.
  const test::CommandResult hht =
      test::RunExecutable("pendulum", "--integrator hht --t-end 0.02 --rtol 1e-8 --max-order 3 --rho-inf 0.5");
  ASSERT_EQ(hht.exit_code, 0) << hht.err;
  EXPECT_EQ(hht.err,
            "pendulum: warning: --rtol, --max-order, --rho-inf do not apply to --integrator hht and are ignored\n");
  const test::CommandResult ida = test::RunExecutable("pendulum", "--t-end 0.02 --dt 1e-4");
  ASSERT_EQ(ida.exit_code, 0) << ida.err;
  EXPECT_EQ(ida.err, "pendulum: warning: --dt does not apply to --integrator ida and is ignored\n");
  // The built-in stepper's own Newton tolerance reaches it (and is reported).
  const test::CommandResult tol = test::RunExecutable("pendulum", "--integrator hht --t-end 0.02 --newton-tol 1e-9");
  ASSERT_EQ(tol.exit_code, 0) << tol.err;
  EXPECT_EQ(tol.err, "");
}

TEST(PendulumExecutable, StepThatDoesNotDivideTheOutputIntervalIsNamed) {
  const test::CommandResult r =
      test::RunExecutable("pendulum", "--integrator hht --t-end 0.02 --dt 0.003 --output-dt 0.01 --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err,
            "pendulum: warning: --dt = 0.003 s does not divide --output-dt = 0.01 s: each output interval takes 4 "
            "steps, the last one shorter\n");
  EXPECT_EQ(nlohmann::json::parse(r.out)["stats"]["steps"], 8);
  const test::CommandResult longer =
      test::RunExecutable("pendulum", "--integrator hht --t-end 0.02 --dt 0.015 --output-dt 0.01");
  ASSERT_EQ(longer.exit_code, 0) << longer.err;
  EXPECT_EQ(longer.err,
            "pendulum: warning: --dt = 0.015 s exceeds --output-dt = 0.01 s: every step is shortened to the output "
            "interval\n");
}

TEST(PendulumExecutable, ProgressGoesToALogOneLinePerPercentWithTheEta) {
  const test::CommandResult r = test::RunExecutable("pendulum", "--integrator hht --t-end 0.05 --progress --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.err);
  int last = -1, count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    ASSERT_EQ(line.rfind("pendulum: ", 0), 0u) << line;
    const int percent = std::stoi(line.substr(10));
    EXPECT_GT(percent, last) << line;
    last = percent;
    EXPECT_NE(line.find(" elapsed "), std::string::npos) << line;
    EXPECT_TRUE(percent == 0 || line.find(" ETA ") != std::string::npos) << line;
  }
  EXPECT_EQ(last, 100);
  EXPECT_EQ(count, 6);  // t = 0, 0.01, ..., 0.05
  // The built-in stepper's statistics are its own: no BDF order, no error test.
  const nlohmann::json stats = nlohmann::json::parse(r.out)["stats"];
  EXPECT_FALSE(stats.contains("last_order"));
  EXPECT_FALSE(stats.contains("error_test_failures"));
  EXPECT_EQ(stats["steps"], 50);
}

TEST(PendulumExecutable, VerboseShowsTheNewtonHistoryPerStepInWords) {
  const test::CommandResult r =
      test::RunExecutable("pendulum", "--integrator hht --t-end 0.003 --output-dt 0.001 --verbose");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* t : {"0.001", "0.002", "0.003"}) {
    EXPECT_NE(r.err.find(std::string("pendulum: t = ") + t + " s: step 0.001 s, "), std::string::npos) << r.err;
  }
  EXPECT_NE(r.err.find(" Newton iterations, max residual "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pendulum: hht: 3 steps, "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("last order"), std::string::npos) << r.err;
}

TEST(PendulumExecutable, HelpShowsOneDefaultPerOption) {
  const test::CommandResult r = test::RunExecutable("pendulum", "--help");
  ASSERT_EQ(r.exit_code, 0);
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t first = line.find("(default ");
    EXPECT_TRUE(first == std::string::npos || line.find("(default ", first + 1) == std::string::npos) << line;
    EXPECT_EQ(line.find("nan"), std::string::npos) << line;
  }
  EXPECT_NE(r.out.find("--newton-tol"), std::string::npos);
}

TEST(PendulumExecutable, BadOptionsExitTwoNamingTheOption) {
  struct Case {
    const char* args;
    const char* fragment;
  };
  const Case cases[] = {
      {"--integrator rk4", "'rk4'"},
      {"--t-end 0", "t_end = 0 s"},
      {"--integrator hht --dt 0", "dt"},
      {"--integrator newmark --dt 5", "--dt = 5 s"},
      {"--rtol 0", "rtol = 0"},
      {"--rho-inf 1.5 --integrator generalized-alpha", "rho_inf"},
      {"--linear-solver lapack", "--linear-solver"},
      {"--elements 0", "elements = 0"},
  };
  for (const Case& c : cases) {
    const test::CommandResult r = test::RunExecutable("pendulum", c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << " -> " << r.err;
  }
}

TEST(PendulumExecutable, CsvToStandardOutputIsTheCsvAlone) {
  // "-" is standard output for every file option; stdout then carries that file alone (no human
  // summary), every row as long as the header.
  const test::CommandResult r = test::RunExecutable("pendulum", "--t-end 0.005 --output-dt 0.001 --csv -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, line;
  ASSERT_TRUE(std::getline(lines, header));
  EXPECT_EQ(header.rfind("t,tip_x,", 0), 0u) << header;
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), std::count(header.begin(), header.end(), ',')) << line;
  }
  EXPECT_EQ(rows, 6);
}

}  // namespace
}  // namespace ancf
