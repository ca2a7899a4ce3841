// Interruption (docs/reliability.md, section 4.3): SIGINT and SIGTERM stop each executable family
// (dynamics, a sequence of static runs, modal runs, the model-file runner) at its next step with
// everything written so far, VTK frames and CSV rows in step, the summary saying "interrupted",
// and exit code 128 + the signal; a second signal ends the process at once (by the signal).
// Also the summary written when the machinery fails during set-up (memory exhausted under a
// process limit), and checkpoints continued by --resume.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

extern char** environ;

namespace ancf {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Longest wait for a run to reach the state a test interrupts it in, and for a stopped run to
// end [s]: each takes well under a second; more means a run does not stop.
constexpr double kPatience = 60.0;

// A running executable, its output to files in dir.
class Process {
 public:
  Process(const std::string& exe, const std::vector<std::string>& args, const fs::path& dir) {
    std::vector<std::string> all{test::kBinDir + "/" + exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, (dir / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, (dir / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int error = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) pid_ = -1;
  }
  ~Process() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool started() const { return pid_ > 0; }
  void Signal(int signal) const { kill(pid_, signal); }
  // Sends signal and returns the exit code once the process has ended (-1: it did not end
  // normally, or not within kPatience).
  int Interrupt(int signal) {
    Signal(signal);
    int status = 0;
    return Wait(status) && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // The wait status once it has ended; false when it has not within kPatience.
  bool Wait(int& status) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(kPatience);
    while (std::chrono::steady_clock::now() < until) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  pid_t pid_ = -1;
};

// Polls until ready() (true) or kPatience has passed (false).
bool WaitUntil(const std::function<bool()>& ready) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(kPatience);
  while (std::chrono::steady_clock::now() < until) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::size_t Count(const fs::path& dir, const std::string& extension) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == extension ? 1 : 0;
  return n;
}

void ExpectInterrupted(const json& j, const std::string& signal) {
  EXPECT_EQ(j.value("status", ""), "interrupted") << j.dump(2);
  EXPECT_EQ(j.value("flag", ""), "INTERRUPTED");
  ASSERT_TRUE(j["reason"].is_string()) << j.dump(2);
  EXPECT_NE(j["reason"].get<std::string>().find("interrupted by " + signal), std::string::npos) << j["reason"];
}

TEST(Interruption, PendulumStopsAtTheNextStepWithCsvAndVtkInStep) {
  const fs::path dir = test::ScratchDir("interrupt_pendulum");
  const fs::path csv = dir / "r.csv", summary = dir / "r.json", vtk = dir / "vtk";
  Process p("pendulum",
            {"--integrator", "hht", "--elements", "8", "--t-end", "1000", "--csv", csv.string(), "--json",
             summary.string(), "--vtk", vtk.string()},
            dir);
  ASSERT_TRUE(p.started());
  ASSERT_TRUE(WaitUntil([&] { return test::Lines(csv).size() >= 5; }));
  EXPECT_EQ(p.Interrupt(SIGINT), 130) << test::ReadFile(dir / "stderr");
  const json j = json::parse(test::ReadFile(summary));
  ExpectInterrupted(j, "SIGINT");
  // Every sample is a CSV row and a VTK frame; the last one is the time reached.
  const std::vector<std::string> rows = test::Lines(csv);
  EXPECT_EQ(Count(vtk, ".vtu"), rows.size() - 1);
  EXPECT_EQ(std::stod(rows.back().substr(0, rows.back().find(','))), j["final"]["t"].get<double>());
  EXPECT_GE(j["t_reached"].get<double>(), j["final"]["t"].get<double>());
  EXPECT_EQ(Count(dir, ".tmp") + Count(vtk, ".tmp"), 0u);
}

TEST(Interruption, StaticRunsEndWithTheRunInProgress) {
  const fs::path dir = test::ScratchDir("interrupt_clamped");
  const fs::path csv = dir / "r.csv", summary = dir / "r.json";
  // Two quick runs, then one of many short load steps (seconds in all).
  Process p("clamped_beam",
            {"--elements", "1,2,200", "--load-steps", "9000", "--csv", csv.string(), "--json", summary.string()}, dir);
  ASSERT_TRUE(p.started());
  ASSERT_TRUE(WaitUntil([&] { return test::Lines(csv).size() >= 3; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(p.Interrupt(SIGTERM), 143) << test::ReadFile(dir / "stderr");
  const json j = json::parse(test::ReadFile(summary));
  ExpectInterrupted(j, "SIGTERM");
  ASSERT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["runs"][2]["status"], "interrupted");
  EXPECT_GT(j["runs"][2]["load_factor"].get<double>(), 0.0);  // the load steps done are kept
  const std::vector<std::string> rows = test::Lines(csv);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_NE(rows[3].find(",interrupted"), std::string::npos) << rows[3];
}

TEST(Interruption, ModalRunsStopBeforeTheNextRun) {
  const fs::path dir = test::ScratchDir("interrupt_modal");
  const fs::path summary = dir / "r.json";
  Process p("modal",
            {"--elements", "1000,1000,1000,1000,1000,1000,1000,1000,1000,1000,1000,1000,1000,1000,1000,1000",
             "--solver", "sparse", "--json", summary.string()},
            dir);
  ASSERT_TRUE(p.started());
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  EXPECT_EQ(p.Interrupt(SIGINT), 130) << test::ReadFile(dir / "stderr");
  const json j = json::parse(test::ReadFile(summary));
  ExpectInterrupted(j, "SIGINT");
  EXPECT_LT(j["runs"].size(), 16u);
}

TEST(Interruption, RunnerKeepsItsProbesAndSummary) {
  const fs::path dir = test::ScratchDir("interrupt_runner");
  std::string model = test::ReadFile(fs::path(ANCFDAE_SOURCE_DIR) / "examples" / "pendulum.json");
  model.replace(model.find("\"t_end\": 2"), 10, "\"t_end\": 1000");
  std::ofstream(dir / "model.json") << model;
  const fs::path out = dir / "out";
  Process p("ancfdae", {"run", (dir / "model.json").string(), "--out", out.string()}, dir);
  ASSERT_TRUE(p.started());
  ASSERT_TRUE(WaitUntil([&] { return test::Lines(out / "probes.csv").size() >= 5; }));
  EXPECT_EQ(p.Interrupt(SIGINT), 130) << test::ReadFile(dir / "stderr");
  const json j = json::parse(test::ReadFile(out / "summary.json"));
  ExpectInterrupted(j, "SIGINT");
  EXPECT_EQ(j["report"]["status"], "interrupted");
  EXPECT_EQ(j["samples"].get<std::size_t>(), test::Lines(out / "probes.csv").size() - 1);
}

TEST(Interruption, SecondSignalEndsAtOnce) {
  const fs::path dir = test::ScratchDir("interrupt_second");
  // A model build long enough (seconds) that the first signal waits for the first load step.
  Process p("clamped_beam", {"--elements", "30000", "--json", (dir / "r.json").string()}, dir);
  ASSERT_TRUE(p.started());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  p.Signal(SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto second = std::chrono::steady_clock::now();
  p.Signal(SIGINT);
  int status = 0;
  ASSERT_TRUE(p.Wait(status));
  // Ended by the signal itself, promptly (the build alone takes seconds).
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - second).count(), 1.0);
}

#if defined(__SANITIZE_ADDRESS__)
#define ANCFDAE_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ANCFDAE_UNDER_ASAN 1
#endif
#endif

TEST(SetUpFailure, ExhaustedMemoryStillWritesTheSummary) {
#ifdef ANCFDAE_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit this test sets";
#else
  const fs::path dir = test::ScratchDir("interrupt_memory");
  // The exit code of a process that ended normally (-1 otherwise).
  const auto ExitCode = [](int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; };
  // 1 GB of address space: the dense modal problem of 12012 coordinates (about 7 GB, which
  // fits this machine's memory and passes the size check) and the dense IDA Jacobian of 14430
  // unknowns (1.7 GB) cannot be allocated.
  const std::string limit = "ulimit -v 1000000; exec " + test::kBinDir + "/";
  const std::string modal = limit + "modal --threads 1 --elements 1000 --solver dense --json " +
                            (dir / "m.json").string() + " >/dev/null 2>&1";
  const int modal_status = std::system(modal.c_str());
  EXPECT_EQ(ExitCode(modal_status), 3);
  const json m = json::parse(test::ReadFile(dir / "m.json"));
  EXPECT_EQ(m["scenario"], "modal");
  EXPECT_EQ(m["status"], "failed");
  EXPECT_EQ(m["flag"], "OUT_OF_MEMORY");
  const std::string pendulum = limit +
                               "pendulum --threads 1 --elements 600 --t-end 0.01 --linear-solver dense --json " +
                               (dir / "p.json").string() + " >/dev/null 2>&1";
  const int pendulum_status = std::system(pendulum.c_str());
  EXPECT_EQ(ExitCode(pendulum_status), 3);
  const json p = json::parse(test::ReadFile(dir / "p.json"));
  EXPECT_EQ(p["status"], "failed");
  EXPECT_EQ(p["flag"], "SOLVER_ERROR");
  EXPECT_NE(p["reason"].get<std::string>().find("SUNDenseMatrix failed"), std::string::npos) << p["reason"];
  EXPECT_EQ(Count(dir, ".tmp"), 0u);
#endif
}

}  // namespace
}  // namespace ancf

namespace ancf {
namespace {

// ---- Checkpoints and resuming ----

TEST(ResumeExecutable, AnInterruptedPendulumResumesToTheUninterruptedCsvBitwise) {
  const fs::path dir = test::ScratchDir("interrupt_resume_pendulum");
  const std::string run = "--integrator hht --elements 8 --t-end 10 --output-dt 0.01";
  const test::CommandResult full = test::RunExecutable(
      "pendulum", run + " --csv " + (dir / "full.csv").string() + " --json " + (dir / "full.json").string());
  ASSERT_EQ(full.exit_code, 0) << full.err;
  // Interrupted by SIGINT, then continued from its checkpoint into the same CSV and VTK folder.
  const fs::path csv = dir / "r.csv", checkpoint = dir / "state.json", vtk = dir / "vtk";
  std::vector<std::string> args{"--integrator", "hht",        "--elements",   "8",
                                "--t-end",      "10",         "--output-dt",  "0.01",
                                "--csv",        csv.string(), "--json",       (dir / "r.json").string(),
                                "--vtk",        vtk.string(), "--checkpoint", checkpoint.string()};
  {
    Process p("pendulum", args, dir);
    ASSERT_TRUE(p.started());
    ASSERT_TRUE(WaitUntil([&] { return test::Lines(csv).size() >= 20; }));
    ASSERT_EQ(p.Interrupt(SIGINT), 130) << test::ReadFile(dir / "stderr");
  }
  ASSERT_TRUE(fs::exists(checkpoint));
  ASSERT_LT(test::Lines(csv).size(), test::Lines(dir / "full.csv").size());
  const test::CommandResult resumed =
      test::RunExecutable("pendulum", run + " --csv " + csv.string() + " --json " + (dir / "r.json").string() +
                                          " --vtk " + vtk.string() + " --resume " + checkpoint.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(test::ReadFile(csv), test::ReadFile(dir / "full.csv"));
  const json a = json::parse(test::ReadFile(dir / "full.json")), b = json::parse(test::ReadFile(dir / "r.json"));
  EXPECT_EQ(b["energy_drift_relative"], a["energy_drift_relative"]);
  EXPECT_EQ(b["final"], a["final"]);
  EXPECT_EQ(b["stats"]["steps"], a["stats"]["steps"]);
  EXPECT_EQ(Count(vtk, ".vtu"), test::Lines(csv).size() - 1);
}

TEST(ResumeExecutable, ACheckpointOfAnotherModelIsRefused) {
  const fs::path dir = test::ScratchDir("interrupt_resume_other");
  const fs::path checkpoint = dir / "state.json";
  const test::CommandResult stopped =
      test::RunExecutable("pendulum", "--integrator hht --t-end 1 --max-steps 10 --checkpoint " + checkpoint.string());
  ASSERT_EQ(stopped.exit_code, 3) << stopped.err;
  ASSERT_TRUE(fs::exists(checkpoint));
  const test::CommandResult other =
      test::RunExecutable("pendulum", "--integrator hht --t-end 1 --elements 6 --resume " + checkpoint.string());
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("a checkpoint of another model or analysis"), std::string::npos) << other.err;
  const test::CommandResult garbage = test::RunExecutable("pendulum", "--resume /dev/null");
  EXPECT_EQ(garbage.exit_code, 2);
  EXPECT_NE(garbage.err.find("--resume /dev/null: not a readable checkpoint"), std::string::npos) << garbage.err;
}

TEST(ResumeExecutable, AResumedRunThatStopsAtOnceEndsWhereItResumed) {
  // The step budget (not part of the model's identity) used up by the first run: the resumed
  // one stops before its first step, for either integrator, reporting the state it resumed.
  for (const std::string integrator : {"hht", "ida"}) {
    const fs::path dir = test::ScratchDir("interrupt_resume_at_once_" + integrator);
    const fs::path checkpoint = dir / "state.json";
    const std::string run = "--integrator " + integrator + " --t-end 1 --max-steps 150 --json - --checkpoint ";
    const test::CommandResult first = test::RunExecutable("pendulum", run + checkpoint.string());
    ASSERT_EQ(first.exit_code, 3) << first.err;
    const json stopped = json::parse(first.out);
    const test::CommandResult second =
        test::RunExecutable("pendulum", run + (dir / "again.json").string() + " --resume " + checkpoint.string());
    ASSERT_EQ(second.exit_code, 3) << integrator << ": " << second.err;
    const json again = json::parse(second.out);
    EXPECT_EQ(again["stats"]["steps"], stopped["stats"]["steps"]) << integrator;
    EXPECT_LE(again["final"]["t"].get<double>(), stopped["t_reached"].get<double>()) << integrator;
    EXPECT_GT(again["final"]["t"].get<double>(), 0.0) << integrator;
  }
}

TEST(ResumeExecutable, TheRunnerContinuesAModelFileRunFromItsCheckpoint) {
  const fs::path dir = test::ScratchDir("interrupt_resume_runner");
  std::string model = test::ReadFile(fs::path(ANCFDAE_SOURCE_DIR) / "examples" / "pendulum.json");
  model.replace(model.find("\"csv\": \"probes.csv\","), 20, "\"csv\": \"probes.csv\", \"checkpoint\": \"state.json\",");
  std::ofstream(dir / "model.json") << model;
  const std::string m = (dir / "model.json").string();
  ASSERT_EQ(test::RunExecutable("ancfdae", "run " + m + " --out " + (dir / "full").string()).exit_code, 0);
  const test::CommandResult stopped =
      test::RunExecutable("ancfdae", "run " + m + " --out " + (dir / "r").string() + " --max-steps 777");
  ASSERT_EQ(stopped.exit_code, 3) << stopped.err;
  const test::CommandResult resumed = test::RunExecutable(
      "ancfdae", "run " + m + " --out " + (dir / "r").string() + " --resume " + (dir / "r" / "state.json").string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(test::ReadFile(dir / "r" / "probes.csv"), test::ReadFile(dir / "full" / "probes.csv"));
  const json j = json::parse(test::ReadFile(dir / "r" / "summary.json"));
  EXPECT_EQ(j["status"], "success");
  EXPECT_GT(j["resumed_from"].get<double>(), 0.7);
}

}  // namespace
}  // namespace ancf
