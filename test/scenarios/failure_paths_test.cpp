// Every failure path forced (issue #9): statics not converging (Newton limit, an inverted
// element), IDA and generalized-alpha failures, and each user bound (--max-steps, --max-seconds,
// --max-iterations) in each executable that runs a solver. Each test asserts exit code 3, the
// CSV rows (and VTK frames) up to the failure, and the JSON summary's "status": "failed",
// "reason" in words and the solver's "flag". A killed run leaves valid files.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Time limit of every forced failure [s]: each one fails within a fraction of a second or, for
// the wall-time bounds, within about the bound; more means a bound is not enforced.
constexpr int kTimeLimit = 60;

// The first comma-separated field of a CSV line as a number.
double FirstField(const std::string& line) { return std::stod(line.substr(0, line.find(','))); }

// The failed summary: status, the reason in words, the flag.
void ExpectFailedSummary(const json& j, const std::string& flag, const std::string& reason_fragment) {
  EXPECT_EQ(j.value("status", ""), "failed") << j.dump(2);
  ASSERT_TRUE(j.contains("reason") && j["reason"].is_string()) << j.dump(2);
  EXPECT_NE(j["reason"].get<std::string>().find(reason_fragment), std::string::npos) << j["reason"];
  EXPECT_EQ(j.value("flag", ""), flag) << j.dump(2);
}

// ---- clamped_beam: KINSOL statics ----

TEST(StaticsFailure, NewtonLimitKeepsEveryRunInCsvAndJson) {
  const fs::path dir = test::ScratchDir("failure_newton_limit");
  const test::CommandResult r =
      test::RunExecutable("clamped_beam",
                          "--elements 2,4 --load-steps 1 --max-iterations 1 --json " + (dir / "r.json").string() +
                              " --csv " + (dir / "r.csv").string(),
                          kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const json j = json::parse(test::ReadFile(dir / "r.json"));
  ExpectFailedSummary(j, "KIN_MAXITER_REACHED", "did not converge beyond load factor 0");
  EXPECT_NE(j["reason"].get<std::string>().find("within max_iterations"), std::string::npos) << j["reason"];
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const json& run : j["runs"]) {
    EXPECT_EQ(run["status"], "failed");
    EXPECT_EQ(run["flag"], "KIN_MAXITER_REACHED");
    EXPECT_EQ(run["load_factor"], 0.0);
  }
  const std::vector<std::string> csv = test::Lines(dir / "r.csv");
  ASSERT_EQ(csv.size(), 3u);  // header and one row per run
  EXPECT_NE(csv[1].find(",failed"), std::string::npos) << csv[1];
}

TEST(StaticsFailure, MomentThatInvertsAnElementNamesIt) {
  const fs::path dir = test::ScratchDir("failure_inverted");
  const test::CommandResult r = test::RunExecutable(
      "clamped_beam", "--elements 2 --moment 0,0,1e9 --json " + (dir / "r.json").string(), kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const json j = json::parse(test::ReadFile(dir / "r.json"));
  ExpectFailedSummary(j, "KIN_REPTD_SYSFUNC_ERR", "inverted element, det F <= 0");
  EXPECT_NE(r.out.find("KIN_REPTD_SYSFUNC_ERR"), std::string::npos) << r.out;
}

TEST(StaticsFailure, MaxStepsStopsAtTheLoadFactorReached) {
  const fs::path dir = test::ScratchDir("failure_static_steps");
  const test::CommandResult r = test::RunExecutable(
      "clamped_beam", "--elements 4 --load-steps 10 --max-steps 3 --json " + (dir / "r.json").string(), kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const json j = json::parse(test::ReadFile(dir / "r.json"));
  ExpectFailedSummary(j, "MAX_STEPS", "step limit max_steps = 3");
  // Three accepted steps of 0.1 (no bisection on this load), then the bound.
  EXPECT_NEAR(j["runs"][0]["load_factor"].get<double>(), 0.3, 1e-12);
  EXPECT_EQ(j["runs"][0]["load_steps"], 3);
}

TEST(StaticsFailure, MaxSecondsStopsTheRuns) {
  const fs::path dir = test::ScratchDir("failure_static_seconds");
  const test::CommandResult r = test::RunExecutable(
      "clamped_beam", "--elements 8,8 --max-seconds 1e-6 --json " + (dir / "r.json").string(), kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const json j = json::parse(test::ReadFile(dir / "r.json"));
  ExpectFailedSummary(j, "MAX_SECONDS", "wall-time limit max_seconds = 1e-06 s");
}

TEST(StaticsFailure, MaxIterationsIsEnforcedNotJustAccepted) {
  // The same solve passes with the default 50 and fails with 2 Newton iterations per step.
  const test::CommandResult ok =
      test::RunExecutable("clamped_beam", "--elements 4 --load-steps 1 --json -", kTimeLimit);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_GT(json::parse(ok.out)["runs"][0]["newton_iterations"].get<long>(), 2);
  const test::CommandResult bad =
      test::RunExecutable("clamped_beam", "--elements 4 --load-steps 1 --max-iterations 2 --json -", kTimeLimit);
  EXPECT_EQ(bad.exit_code, 3) << bad.err;
  ExpectFailedSummary(json::parse(bad.out), "KIN_MAXITER_REACHED", "within max_iterations");
}

// ---- pendulum: IDA ----

// The pendulum's CSV: header, then rows at t = 0, output_dt, ... up to t_reached.
void ExpectRowsUpTo(const fs::path& csv, double t_reached, double output_dt) {
  const std::vector<std::string> lines = test::Lines(csv);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("t,tip_x", 0), 0u);
  const std::size_t rows = static_cast<std::size_t>(std::floor(t_reached / output_dt + 1e-9)) + 1;
  EXPECT_EQ(lines.size(), rows + 1) << "t_reached = " << t_reached;
  EXPECT_NEAR(FirstField(lines.back()), t_reached, 1e-12);
  for (const std::string& line : lines) EXPECT_EQ(std::count(line.begin(), line.end(), ','), 10) << line;
}

TEST(IdaFailure, MaxStepsEndsWithIdaTooMuchWork) {
  const fs::path dir = test::ScratchDir("failure_ida_steps");
  const test::CommandResult r = test::RunExecutable(
      "pendulum",
      "--t-end 0.5 --max-steps 50 --json " + (dir / "r.json").string() + " --csv " + (dir / "r.csv").string(),
      kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const json j = json::parse(test::ReadFile(dir / "r.json"));
  ExpectFailedSummary(j, "IDA_TOO_MUCH_WORK", "step limit max_steps = 50");
  EXPECT_EQ(j["stats"]["steps"], 50);
  const double t_reached = j["t_reached"].get<double>();
  EXPECT_LT(t_reached, 0.5);
  ExpectRowsUpTo(dir / "r.csv", t_reached, 0.01);
}

TEST(IdaFailure, MaxSecondsInterruptsALongOutputInterval) {
  // One output interval of 1 s at an impossible tolerance: without the bound inside the
  // interval this runs for minutes.
  const fs::path dir = test::ScratchDir("failure_ida_seconds");
  const auto start = std::chrono::steady_clock::now();
  const test::CommandResult r = test::RunExecutable(
      "pendulum", "--t-end 1 --output-dt 1 --rtol 1e-14 --max-seconds 0.5 --json " + (dir / "r.json").string(),
      kTimeLimit);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  // Start-up and the last residual evaluation on top of the 0.5 s bound, on a shared machine [s].
  constexpr double kWallSlack = 10.0;
  EXPECT_LT(wall, 0.5 + kWallSlack);
  const json j = json::parse(test::ReadFile(dir / "r.json"));
  ExpectFailedSummary(j, "MAX_SECONDS", "wall-time limit max_seconds = 0.5 s");
  EXPECT_EQ(j["final"]["t"], 0.0);
}

// The three ways an IDA step fails, each forced with a minimum step (--min-step) so that IDA
// reports the failure instead of crawling on with ever smaller steps; all three fail in the
// first step, so the CSV keeps the initial row.
struct IdaCase {
  const char* name;
  const char* args;
  const char* flag;
  const char* reason;
};

TEST(IdaFailure, EachStepFailureIsReportedWithIdasFlag) {
  const IdaCase cases[] = {
      {"conv", "--max-iterations 1 --min-step 1e-4", "IDA_CONV_FAIL", "Newton iteration failed to converge"},
      {"err", "--rtol 1e-13 --min-step 1e-4", "IDA_ERR_FAIL", "local error test failed"},
      {"res", "--gravity 0,-1e12,0 --min-step 1e-5", "IDA_REP_RES_ERR", "inverted element, det F <= 0"},
  };
  for (const IdaCase& c : cases) {
    const fs::path dir = test::ScratchDir(std::string("failure_ida_") + c.name);
    const test::CommandResult r =
        test::RunExecutable("pendulum",
                            std::string("--t-end 0.5 ") + c.args + " --json " + (dir / "r.json").string() + " --csv " +
                                (dir / "r.csv").string(),
                            kTimeLimit);
    ASSERT_EQ(r.exit_code, 3) << c.args << ": " << r.out << r.err;
    const json j = json::parse(test::ReadFile(dir / "r.json"));
    ExpectFailedSummary(j, c.flag, c.reason);
    EXPECT_NE(j["reason"].get<std::string>().find("IDA failed at t = "), std::string::npos) << j["reason"];
    ExpectRowsUpTo(dir / "r.csv", j["t_reached"].get<double>(), 0.01);
  }
}

// ---- pendulum: the built-in stepper ----

TEST(GeneralizedAlphaFailure, NewtonFailureKeepsRowsAndReportsTheTime) {
  const fs::path dir = test::ScratchDir("failure_alpha_newton");
  const test::CommandResult r = test::RunExecutable(
      "pendulum",
      "--integrator generalized-alpha --dt 0.02 --max-iterations 6 --output-dt 0.02 --t-end 1 --json " +
          (dir / "r.json").string() + " --csv " + (dir / "r.csv").string(),
      kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const json j = json::parse(test::ReadFile(dir / "r.json"));
  ExpectFailedSummary(j, "NEWTON_FAIL", "Newton iteration did not converge at t = ");
  ExpectRowsUpTo(dir / "r.csv", j["t_reached"].get<double>(), 0.02);
}

TEST(GeneralizedAlphaFailure, MaxStepsStopsAtTheStepLimit) {
  const fs::path dir = test::ScratchDir("failure_alpha_steps");
  const test::CommandResult r =
      test::RunExecutable("pendulum",
                          "--integrator hht --dt 1e-3 --t-end 0.5 --max-steps 100 --json " + (dir / "r.json").string() +
                              " --csv " + (dir / "r.csv").string() + " --vtk " + (dir / "vtk").string(),
                          kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const json j = json::parse(test::ReadFile(dir / "r.json"));
  ExpectFailedSummary(j, "MAX_STEPS", "step limit max_steps = 100");
  EXPECT_EQ(j["stats"]["steps"], 100);
  EXPECT_NEAR(j["t_reached"].get<double>(), 0.1, 1e-12);
  ExpectRowsUpTo(dir / "r.csv", 0.1, 0.01);
  // The ParaView frames up to the failure: t = 0, 0.01, ..., 0.1.
  int frames = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "vtk")) frames += e.path().extension() == ".vtu";
  EXPECT_EQ(frames, 11);
}

TEST(GeneralizedAlphaFailure, MaxSecondsStopsTheRun) {
  const test::CommandResult r =
      test::RunExecutable("pendulum", "--integrator newmark --t-end 1 --max-seconds 1e-6 --json -", kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.err;
  ExpectFailedSummary(json::parse(r.out), "MAX_SECONDS", "wall-time limit max_seconds = 1e-06 s");
}

TEST(GeneralizedAlphaFailure, GravityThatInvertsTheBeamEndsCleanly) {
  const fs::path dir = test::ScratchDir("failure_alpha_force");
  const test::CommandResult r = test::RunExecutable(
      "pendulum",
      "--integrator newmark --dt 1e-2 --t-end 0.5 --gravity 0,-1e9,0 --json - --csv " + (dir / "r.csv").string(),
      kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["status"], "failed");
  EXPECT_FALSE(j["reason"].get<std::string>().empty());
  // Whichever way this step fails, the flag names it: the forces (inverted element), a
  // non-finite value or Newton.
  const std::string flag = j["flag"];
  EXPECT_TRUE(flag == "FORCE_FAIL" || flag == "NON_FINITE" || flag == "NEWTON_FAIL") << flag;
  const std::string csv = test::ReadFile(dir / "r.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("inf"), std::string::npos) << csv;
}

// ---- modal ----

TEST(ModalFailure, MaxSecondsKeepsTheRunsDone) {
  const test::CommandResult r = test::RunExecutable("modal", "--elements 1,2 --max-seconds 1e-9 --json -", kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.err;
  const json j = json::parse(r.out);
  ExpectFailedSummary(j, "MAX_SECONDS", "wall-time limit max_seconds = 1e-09 s");
  EXPECT_LT(j["runs"].size(), 2u);
}

// ---- ancfdae run: model files ----

const char* const kBeam = R"({
  "materials": [{"name": "steel", "E": 2.1e11, "nu": 0, "rho": 7850}],
  "bodies": [{"name": "beam", "material": "steel", "length": 1, "elements": 4,
              "section": {"a0": 0.01, "a1": 0.03, "b0": 0.01, "b1": 0.03}}],
  "joints": [{"type": "clamp", "name": "root", "node": "beam:start"}],
  "loads": [{"type": "moment", "node": "beam:end", "moment": [0, 0, MOMENT]}],
  ANALYSIS,
  "outputs": {"vtk": "vtk", "probes": [{"type": "position", "name": "tip", "node": "beam:end"}]}
})";

// Writes kBeam with its analysis and tip moment [N m] into dir/model.json; returns the path.
// The default 1000 N m bends the beam by about 1 rad in statics; applied suddenly in dynamics
// it inverts an element in the first step, so the dynamic tests use 1 N m.
std::string WriteModel(const fs::path& dir, const std::string& analysis, const std::string& moment = "1000") {
  std::string text = kBeam;
  text.replace(text.find("ANALYSIS"), 8, "\"analysis\": " + analysis);
  text.replace(text.find("MOMENT"), 6, moment);
  std::ofstream(dir / "model.json") << text;
  return (dir / "model.json").string();
}

TEST(RunnerFailure, StaticNewtonLimitWritesSummaryAndTheLastConvergedRow) {
  const fs::path dir = test::ScratchDir("failure_runner_static");
  const std::string model = WriteModel(dir, R"({"type": "static", "load_steps": 1, "max_iterations": 1})");
  const test::CommandResult r =
      test::RunExecutable("ancfdae", "run " + model + " --out " + (dir / "out").string(), kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const json j = json::parse(test::ReadFile(dir / "out" / "summary.json"));
  ExpectFailedSummary(j, "KIN_MAXITER_REACHED", "did not converge beyond load factor 0");
  EXPECT_EQ(j["load_factor"], 0.0);
  const std::vector<std::string> csv = test::Lines(dir / "out" / "probes.csv");
  ASSERT_EQ(csv.size(), 2u);  // header, the last converged state (the reference)
  EXPECT_EQ(FirstField(csv[1]), 0.0);
  EXPECT_TRUE(fs::exists(dir / "out" / "vtk" / "static.pvd"));
}

TEST(RunnerFailure, PrestressFailureEndsTheModalAnalysis) {
  const fs::path dir = test::ScratchDir("failure_runner_prestress");
  const std::string model =
      WriteModel(dir, R"({"type": "modal", "modes": 4, "prestress": {"load_steps": 1, "max_iterations": 1}})");
  const test::CommandResult r =
      test::RunExecutable("ancfdae", "run " + model + " --out " + (dir / "out").string(), kTimeLimit);
  ASSERT_EQ(r.exit_code, 3) << r.out << r.err;
  const json j = json::parse(test::ReadFile(dir / "out" / "summary.json"));
  ExpectFailedSummary(j, "KIN_MAXITER_REACHED", "did not converge beyond load factor 0");
  EXPECT_FALSE(j.contains("modes"));  // no modes about an equilibrium that was not found
  ASSERT_EQ(test::Lines(dir / "out" / "probes.csv").size(), 2u);
}

TEST(RunnerFailure, CommandLineBoundsOverrideTheFile) {
  const fs::path dir = test::ScratchDir("failure_runner_bounds");
  const std::string model =
      WriteModel(dir, R"({"type": "dynamic", "integrator": "hht", "t_end": 0.5, "output_dt": 0.01, "dt": 0.001})", "1");
  const std::string out = " --out " + (dir / "out").string();
  // Steps: 100 steps of 1 ms reach t = 0.1 s.
  const test::CommandResult steps =
      test::RunExecutable("ancfdae", "run " + model + out + " --max-steps 100", kTimeLimit);
  ASSERT_EQ(steps.exit_code, 3) << steps.out << steps.err;
  const json js = json::parse(test::ReadFile(dir / "out" / "summary.json"));
  ExpectFailedSummary(js, "MAX_STEPS", "step limit max_steps = 100");
  EXPECT_NEAR(js["t_reached"].get<double>(), 0.1, 1e-12);
  const std::vector<std::string> csv = test::Lines(dir / "out" / "probes.csv");
  ASSERT_EQ(csv.size(), 12u);  // header, t = 0 ... 0.1
  EXPECT_NEAR(FirstField(csv.back()), 0.1, 1e-12);
  int frames = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "out" / "vtk"))
    frames += e.path().extension() == ".vtu";
  EXPECT_EQ(frames, 11);
  // Wall time and Newton iterations.
  const test::CommandResult seconds =
      test::RunExecutable("ancfdae", "run " + model + out + " --max-seconds 1e-6", kTimeLimit);
  ASSERT_EQ(seconds.exit_code, 3) << seconds.err;
  ExpectFailedSummary(json::parse(test::ReadFile(dir / "out" / "summary.json")), "MAX_SECONDS",
                      "max_seconds = 1e-06 s");
  const test::CommandResult newton =
      test::RunExecutable("ancfdae", "run " + model + out + " --max-iterations 1", kTimeLimit);
  ASSERT_EQ(newton.exit_code, 3) << newton.err;
  ExpectFailedSummary(json::parse(test::ReadFile(dir / "out" / "summary.json")), "NEWTON_FAIL", "did not converge");
}

TEST(RunnerFailure, FileBoundsAreEnforced) {
  const fs::path dir = test::ScratchDir("failure_runner_file_bounds");
  const std::string out = " --out " + (dir / "out").string();
  const std::string ida = WriteModel(
      dir, R"({"type": "dynamic", "integrator": "ida", "t_end": 0.5, "output_dt": 0.01, "max_steps": 30})", "1");
  const test::CommandResult r1 = test::RunExecutable("ancfdae", "run " + ida + out, kTimeLimit);
  ASSERT_EQ(r1.exit_code, 3) << r1.out << r1.err;
  ExpectFailedSummary(json::parse(test::ReadFile(dir / "out" / "summary.json")), "IDA_TOO_MUCH_WORK", "max_steps = 30");
  const std::string statics = WriteModel(dir, R"({"type": "static", "max_steps": 2})");
  const test::CommandResult r2 = test::RunExecutable("ancfdae", "run " + statics + out, kTimeLimit);
  ASSERT_EQ(r2.exit_code, 3) << r2.out << r2.err;
  const json j2 = json::parse(test::ReadFile(dir / "out" / "summary.json"));
  ExpectFailedSummary(j2, "MAX_STEPS", "max_steps = 2");
  EXPECT_NEAR(j2["load_factor"].get<double>(), 0.2, 1e-12);
}

// ---- Interrupted runs ----

// Runs "<bin>/<exe> <args>" and kills it with SIGKILL (no chance to clean up) after seconds.
void RunAndKill(const std::string& exe, const std::string& args, int seconds) {
  const std::string cmd = "timeout -s KILL " + std::to_string(seconds) + " " + test::kBinDir + "/" + exe + " " + args +
                          " >/dev/null 2>&1 </dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) || WIFSIGNALED(status));
}

TEST(InterruptedRun, KilledPendulumLeavesCompleteCsvRowsAndNoBrokenJson) {
  const fs::path dir = test::ScratchDir("failure_killed_pendulum");
  const fs::path csv = dir / "r.csv", summary = dir / "r.json";
  // A run that needs far longer than the 3 s it gets.
  RunAndKill("pendulum",
             "--integrator hht --elements 8 --t-end 1000 --csv " + csv.string() + " --json " + summary.string(), 3);
  // Every row written is complete (flushed per output time); the JSON is written only at the end,
  // atomically, so it is absent rather than truncated.
  const std::vector<std::string> lines = test::Lines(csv);
  ASSERT_GE(lines.size(), 2u);
  for (const std::string& line : lines) EXPECT_EQ(std::count(line.begin(), line.end(), ','), 10) << line;
  EXPECT_EQ(test::ReadFile(csv).back(), '\n');
  EXPECT_FALSE(fs::exists(summary));
}

TEST(InterruptedRun, KilledClampedBeamKeepsTheRunsDone) {
  const fs::path dir = test::ScratchDir("failure_killed_clamped");
  const fs::path csv = dir / "r.csv", summary = dir / "r.json";
  // Two quick runs, then one of 20000 elements that cannot finish in the 5 s it gets.
  RunAndKill("clamped_beam", "--elements 1,2,20000 --csv " + csv.string() + " --json " + summary.string(), 5);
  const std::vector<std::string> lines = test::Lines(csv);
  ASSERT_EQ(lines.size(), 3u);  // header and the two runs done
  ASSERT_TRUE(fs::exists(summary));
  const json j = json::parse(test::ReadFile(summary));  // valid JSON, rewritten after each run
  EXPECT_EQ(j["status"], "running");
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs_requested"], 3);
}

}  // namespace
}  // namespace ancf
