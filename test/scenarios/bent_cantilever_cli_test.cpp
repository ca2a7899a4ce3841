// The bent_cantilever executable: the undeformed tip, the 45-degree bend under P = 600 against
// the published tip positions (both formulations, with the torsion stiffness of each), mesh
// convergence, the summary's keys, and its model file run by `ancfdae run`.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

namespace fs = std::filesystem;

// Simo and Vu-Quoc's tip under P = 600, and the bend's undeformed tip (R (1 - cos 45), R sin 45, 0).
const double kPublished[3] = {15.79, 47.23, 53.37};
const double kUndeformed[3] = {100.0 * (1.0 - std::cos(0.25 * std::numbers::pi)),
                               100.0 * std::sin(0.25 * std::numbers::pi), 0.0};

double Distance(const nlohmann::json& tip, const double* expected) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += std::pow(tip[i].get<double>() - expected[i], 2);
  return std::sqrt(sum);
}

TEST(BentCantileverExecutable, UnloadedBendKeepsItsTip) {
  const test::CommandResult r = test::RunExecutable("bent_cantilever", "--elements 8 --load 0 --json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_LE(Distance(j["runs"][0]["tip_position"], kUndeformed), 1e-12 * 100.0);
}

TEST(BentCantileverExecutable, TipUnderP600MatchesThePublishedPositions) {
  // The published tip moved |u| = 59.9 from the undeformed one; the two published solutions
  // differ by 0.11. Converged meshes (32 elements: within 0.01 of 128) land within 0.2 of Simo
  // and Vu-Quoc with the continuum section (measured 0.17), whose torsion stiffness
  // G (Iy + Iz) = G / 6 is that of the polar moment, and within 0.6 with the enhanced one
  // (measured 0.50), whose shear-corrected k G (Iy + Iz) = 0.139 G is close to Saint-Venant's
  // 0.1406 G for a square: the softer torsion lets the tip rise further (z 53.58 against 53.44).
  // 8 elements lock (membrane locking of curved cubic elements): 5 units too stiff.
  for (const auto& [formulation, tolerance] : {std::pair{"continuum", 0.2}, std::pair{"enhanced", 0.6}}) {
    SCOPED_TRACE(formulation);
    const test::CommandResult r = test::RunExecutable(
        "bent_cantilever", std::string("--elements 8,16,32 --load 600 --json - --formulation ") + formulation);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["scenario"], "bent_cantilever");
    EXPECT_EQ(j["status"], "success");
    ASSERT_EQ(j["runs"].size(), 3u);
    for (const char* key : {"elements", "load", "tip_position", "tip_displacement", "newton_iterations", "load_steps",
                            "seconds", "status"}) {
      EXPECT_TRUE(j["runs"][0].contains(key)) << key;
    }
    ASSERT_EQ(j["published"].size(), 2u);
    EXPECT_EQ(j["published"][1]["tip_position"][2], 53.37);
    const nlohmann::json& fine = j["runs"][2];
    EXPECT_EQ(fine["elements"], 32);
    EXPECT_EQ(fine["status"], "converged");
    EXPECT_LE(Distance(fine["tip_position"], kPublished), tolerance);
    const double coarse = Distance(j["runs"][0]["tip_position"], kPublished);
    const double medium = Distance(j["runs"][1]["tip_position"], kPublished);
    EXPECT_GT(coarse, 10.0 * tolerance);  // locked
    EXPECT_LT(medium, coarse);
  }
}

TEST(BentCantileverExecutable, DumpedModelRunsToTheSameTip) {
  const fs::path model = fs::temp_directory_path() / "ancfdae_bent_cantilever_model.json";
  const fs::path out = fs::temp_directory_path() / "ancfdae_bent_cantilever_run";
  fs::remove_all(out);
  const test::CommandResult r =
      test::RunExecutable("bent_cantilever", "--elements 16 --load 450 --json - --dump-model " + model.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const test::CommandResult run = test::RunExecutable("ancfdae", "run " + model.string() + " --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(test::ReadFile(out / "summary.json"));
  const nlohmann::json& tip = j["runs"][0]["tip_position"];
  const double expected[3] = {tip[0], tip[1], tip[2]};
  EXPECT_LE(Distance(summary["probes"]["tip"], expected), 1e-12 * 100.0);
  fs::remove(model);
  fs::remove_all(out);
}

}  // namespace
}  // namespace ancf
