// The ancfdae runner: validate and run, exit codes (2 bad input with one line, 3 solver failure
// after writing the summary), `--dump-model` of the three scenarios reproduced bit for bit by
// `ancfdae run`, and every file in examples/ validating and running.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json ReadJson(const fs::path& path) { return json::parse(test::ReadFile(path)); }

// The first n comma-separated fields of every line of a CSV text.
std::vector<std::string> Columns(const std::string& text, int n) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::size_t end = std::string::npos, from = 0;
    for (int i = 0; i < n; ++i) {
      end = line.find(',', from);
      if (end == std::string::npos) break;
      from = end + 1;
    }
    rows.push_back(line.substr(0, end));
  }
  return rows;
}

const char* const kSmall = R"({
  "materials": [{"name": "steel", "E": 2.1e11, "nu": 0, "rho": 7850}],
  "bodies": [{"name": "beam", "material": "steel", "length": 1, "elements": 4,
              "section": {"a0": 0.01, "a1": 0.03, "b0": 0.01, "b1": 0.03}}],
  "joints": [{"type": "clamp", "name": "root", "node": "beam:start"}],
  "loads": [{"type": "moment", "node": "beam:end", "moment": [0, 0, 1000]}],
  "analysis": {"type": "static", "load_steps": 1, "max_iterations": 2},
  "outputs": {"probes": [{"type": "position", "name": "tip", "node": "beam:end"}]}
})";

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

TEST(AncfdaeCli, ValidatePrintsTheCounts) {
  const fs::path dir = test::ScratchDir("cli_validate");
  WriteText(dir / "m.json", kSmall);
  const test::CommandResult r = test::RunExecutable("ancfdae", "validate " + (dir / "m.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            (dir / "m.json").string() + ": valid (1 bodies, 5 nodes, 1 constraints, 0 redundant equations removed)\n");
}

TEST(AncfdaeCli, BadInputExitsTwoWithOneLine) {
  const fs::path dir = test::ScratchDir("cli_bad");
  std::string text = kSmall;
  text.replace(text.find("\"a1\": 0.03"), 10, "\"a1\": -0.01");
  WriteText(dir / "m.json", text);
  for (const char* command : {"validate ", "run "}) {
    const test::CommandResult r = test::RunExecutable("ancfdae", command + (dir / "m.json").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err,
              "ancfdae: error: " + (dir / "m.json").string() +
                  ": bodies[0].section.a1: beam 'beam' a1 = -0.01 m: must be > 0 (section side along y at the end)\n");
  }
  const test::CommandResult missing = test::RunExecutable("ancfdae", "run " + (dir / "none.json").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
  EXPECT_EQ(test::RunExecutable("ancfdae", "").exit_code, 2);
  EXPECT_EQ(test::RunExecutable("ancfdae", "frobnicate x.json").exit_code, 2);
}

TEST(AncfdaeCli, ModesPastBucklingAreReportedUnstableWithAWarning) {
  // examples/clamped_clamped_prestressed_modal.json under 100 kN instead of 20 kN, beyond its
  // buckling load (about 71 kN): the first bending pair is unstable, reported with a negative
  // frequency and its growth rate, and one warning line.
  const fs::path dir = fs::temp_directory_path() / "ancfdae_cli_unstable";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text =
      test::ReadFile(fs::path(ANCFDAE_SOURCE_DIR) / "examples" / "clamped_clamped_prestressed_modal.json");
  const std::string load = "[-20000, 0, 0]";
  ASSERT_NE(text.find(load), std::string::npos);
  text.replace(text.find(load), load.size(), "[-100000, 0, 0]");
  std::ofstream(dir / "m.json") << text;
  const test::CommandResult r =
      test::RunExecutable("ancfdae", "run " + (dir / "m.json").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("ancfdae: warning: 2 unstable modes (omega^2 < 0, growth rates"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::ReadFile(dir / "out" / "summary.json"));
  EXPECT_EQ(j["modes"][0]["kind"], "unstable");
  EXPECT_LT(j["modes"][0]["frequency_hz"].get<double>(), 0.0);
  EXPECT_NEAR(j["modes"][0]["growth_rate"].get<double>(), -j["modes"][0]["omega_rad_s"].get<double>(), 1e-12);
  EXPECT_GT(j["modes"][2]["frequency_hz"].get<double>(), 0.0);
  fs::remove_all(dir);
}

// --set overrides a value by its JSON path: the run equals one of the edited file, the summary
// records the overrides, and a bad path or value is bad input naming it.
TEST(AncfdaeCli, SetEqualsEditingTheFile) {
  const fs::path dir = test::ScratchDir("cli_set");
  WriteText(dir / "m.json", kSmall);
  std::string edited = kSmall;
  edited.replace(edited.find("2.1e11"), 6, "1.5e11");
  edited.replace(edited.find("\"max_iterations\": 2"), 19, "\"max_iterations\": 20");
  WriteText(dir / "edited.json", edited);
  const test::CommandResult set = test::RunExecutable(
      "ancfdae", "run " + (dir / "m.json").string() +
                     " --set materials[0].E=1.5e11 --set analysis.max_iterations=20 --out " + (dir / "set").string());
  ASSERT_EQ(set.exit_code, 0) << set.err;
  const test::CommandResult file =
      test::RunExecutable("ancfdae", "run " + (dir / "edited.json").string() + " --out " + (dir / "file").string());
  ASSERT_EQ(file.exit_code, 0) << file.err;
  EXPECT_EQ(test::ReadFile(dir / "set" / "probes.csv"), test::ReadFile(dir / "file" / "probes.csv"));
  const json summary = ReadJson(dir / "set" / "summary.json");
  EXPECT_EQ(summary["overrides"], json::parse(R"({"materials[0].E": 1.5e11, "analysis.max_iterations": 20})"));
  EXPECT_EQ(summary["probes"], ReadJson(dir / "file" / "summary.json")["probes"]);
  EXPECT_FALSE(ReadJson(dir / "file" / "summary.json").contains("overrides"));

  const std::string m = (dir / "m.json").string();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--set materials[2].E=1", m + ": materials[2]: no such item (materials has 1)"},
      {"--set materials[0].E=stiff", m + ": materials[0].E: \"stiff\" is a string, expected a number [Pa]"},
      {"--set materials[0].EE=1", m + ": materials[0].EE: unknown key"},
      {"--set E", "--set E: expected PATH=VALUE, such as materials[0].E=2e8"},
  };
  for (const auto& [option, message] : bad) {
    const test::CommandResult r =
        test::RunExecutable("ancfdae", "run " + m + " " + option + " --out " + (dir / "bad").string());
    EXPECT_EQ(r.exit_code, 2) << option;
    EXPECT_EQ(r.err.substr(0, ("ancfdae: error: " + message).size()), "ancfdae: error: " + message) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(AncfdaeCli, ExecutableOptionsAreTakenAfterTheSubcommand) {
  const fs::path out = fs::temp_directory_path() / "ancfdae_cli_threads";
  fs::remove_all(out);
  const test::CommandResult r =
      test::RunExecutable("ancfdae", "run " + std::string(ANCFDAE_SOURCE_DIR) + "/examples/spring_damper.json --out " +
                                         out.string() + " --threads 1");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  fs::remove_all(out);
}

TEST(AncfdaeCli, SolverFailureExitsThreeAfterWritingTheSummary) {
  const fs::path dir = test::ScratchDir("cli_fail");
  WriteText(dir / "m.json", kSmall);
  const test::CommandResult r =
      test::RunExecutable("ancfdae", "run " + (dir / "m.json").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  const json s = ReadJson(dir / "out" / "summary.json");
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["report"]["status"], "failed");
  EXPECT_TRUE(fs::exists(dir / "out" / "probes.csv"));
}

TEST(AncfdaeCli, ClampedBeamDumpReproducesTheScenario) {
  const fs::path dir = test::ScratchDir("cli_clamped");
  const test::CommandResult s =
      test::RunExecutable("clamped_beam", "--elements 8,2 --moment 0,0,500 --force 0,-20,5 --json " +
                                              (dir / "s.json").string() + " --dump-model " + (dir / "m.json").string());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const test::CommandResult r =
      test::RunExecutable("ancfdae", "run " + (dir / "m.json").string() + " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json scenario = ReadJson(dir / "s.json")["runs"][0];
  const json ours = ReadJson(dir / "summary.json");
  EXPECT_EQ(scenario["elements"], 8);
  EXPECT_EQ(ours["nodes"], 9);
  EXPECT_EQ(ours["probes"]["tip"], scenario["tip_position"]);
  EXPECT_EQ(ours["probes"]["tip_displacement"], scenario["tip_displacement"]);
  EXPECT_EQ(ours["probes"]["tip_rotation"], scenario["tip_rotation"]);
  EXPECT_EQ(ours["newton_iterations"], scenario["newton_iterations"]);
  EXPECT_EQ(ours["load_steps"], scenario["load_steps"]);
}

TEST(AncfdaeCli, PendulumDumpReproducesTheTrajectory) {
  for (const char* integrator : {"generalized-alpha", "ida"}) {
    const fs::path dir = test::ScratchDir(std::string("cli_pendulum_") + integrator);
    const test::CommandResult s =
        test::RunExecutable("pendulum", std::string("--integrator ") + integrator + " --t-end 0.1 --quiet --json " +
                                            (dir / "s.json").string() + " --csv " + (dir / "s.csv").string() +
                                            " --dump-model " + (dir / "m.json").string());
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const test::CommandResult r =
        test::RunExecutable("ancfdae", "run " + (dir / "m.json").string() + " --out " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json scenario = ReadJson(dir / "s.json");
    const json ours = ReadJson(dir / "summary.json");
    EXPECT_EQ(ours["probes"]["tip"], scenario["final"]["tip_position"]) << integrator;
    EXPECT_EQ(ours["stats"]["steps"], scenario["stats"]["steps"]) << integrator;
    EXPECT_EQ(ours["stats"]["newton_iterations"], scenario["stats"]["newton_iterations"]) << integrator;
    // Every CSV row: t and the tip position, digit for digit (both written with 17 digits).
    const std::vector<std::string> a = Columns(test::ReadFile(dir / "s.csv"), 4);
    const std::vector<std::string> b = Columns(test::ReadFile(dir / "probes.csv"), 4);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 10u);
    EXPECT_EQ(b[0], "t,tip_x,tip_y,tip_z");
    for (std::size_t i = 1; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << integrator << " row " << i;
  }
}

TEST(AncfdaeCli, ModalDumpReproducesTheFrequencies) {
  for (const char* supports : {"simply", "clamped-clamped"}) {
    const fs::path dir = test::ScratchDir(std::string("cli_modal_") + supports);
    const test::CommandResult s =
        test::RunExecutable("modal", std::string("--elements 10 --taper I --supports ") + supports + " --json " +
                                         (dir / "s.json").string() + " --dump-model " + (dir / "m.json").string());
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const test::CommandResult r =
        test::RunExecutable("ancfdae", "run " + (dir / "m.json").string() + " --out " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json scenario = ReadJson(dir / "s.json")["runs"][0]["modes"];
    const json ours = ReadJson(dir / "summary.json")["modes"];
    ASSERT_EQ(ours.size(), scenario.size());
    for (std::size_t i = 0; i < ours.size(); ++i) {
      EXPECT_EQ(ours[i]["frequency_hz"], scenario[i]["frequency_hz"]) << supports << " mode " << i;
      EXPECT_EQ(ours[i]["kind"], scenario[i]["kind"]) << supports << " mode " << i;
    }
  }
}

TEST(AncfdaeCli, EveryExampleValidatesAndRuns) {
  const fs::path examples = fs::path(ANCFDAE_SOURCE_DIR) / "examples";
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(examples)) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 5u);
  for (const fs::path& file : files) {
    const test::CommandResult v = test::RunExecutable("ancfdae", "validate " + file.string());
    EXPECT_EQ(v.exit_code, 0) << file << ": " << v.err;
    const fs::path dir = test::ScratchDir("cli_example_" + file.stem().string());
    const test::CommandResult r = test::RunExecutable("ancfdae", "run " + file.string() + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 0) << file << ": " << r.err;
    EXPECT_EQ(ReadJson(dir / "summary.json")["status"], "success") << file;
  }
}

}  // namespace
}  // namespace ancf
