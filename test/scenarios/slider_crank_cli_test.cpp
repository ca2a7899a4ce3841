// The slider_crank executable against the rigid slider-crank's closed form (near-rigid rod),
// IDA against generalized-alpha, the driver's work against the change of kinetic plus elastic
// energy, the summary's keys; and the all-rigid slider-crank model file, whose planar loop of 3-D
// revolutes has redundant equations that are found, removed and reported.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

namespace fs = std::filesystem;

constexpr double kCrank = 0.15, kRod = 0.30, kOmega = 150.0;

// The rigid slider-crank at crank angle phi: slider x and rod angle (from +x) [m, rad].
double RigidSliderX(double phi) {
  return kCrank * std::cos(phi) + std::sqrt(kRod * kRod - std::pow(kCrank * std::sin(phi), 2));
}
double RigidRodAngle(double phi) { return -std::asin(kCrank * std::sin(phi) / kRod); }

fs::path Scratch(const std::string& name) { return fs::temp_directory_path() / ("ancfdae_slider_crank_" + name); }

TEST(SliderCrankExecutable, NearRigidRodFollowsTheRigidMechanism) {
  // E = 2e14 Pa: the rod's elastic motion is 1000 times smaller than the default's (1e-8 m).
  const fs::path csv = Scratch("rigid.csv");
  const test::CommandResult r = test::RunExecutable(
      "slider_crank", "--E 2e14 --integrator generalized-alpha --t-end 0.05 --json - --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenario"], "slider_crank");
  EXPECT_EQ(j["status"], "success");
  for (const char* key :
       {"input", "stats", "final", "max_constraint_violation", "redundant_removed", "reason", "flag"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const auto c = test::ReadCsv(csv);
  ASSERT_EQ(c.at("t").size(), 501u);  // t = 0, 1e-4, ..., 0.05: more than a crank turn
  for (std::size_t k = 0; k < c.at("t").size(); ++k) {
    const double phi = kOmega * c.at("t")[k];
    EXPECT_NEAR(c.at("crank_angle")[k], phi, 1e-9);
    EXPECT_NEAR(c.at("slider_x")[k], RigidSliderX(phi), 1e-6) << c.at("t")[k];
    EXPECT_NEAR(c.at("rod_angle")[k], RigidRodAngle(phi), 1e-6) << c.at("t")[k];
  }
  EXPECT_NEAR(j["final"]["crank_angle"].get<double>(), 7.5, 1e-9);
  fs::remove(csv);
}

TEST(SliderCrankExecutable, IdaAndGeneralizedAlphaAgree) {
  // The default steel rod. The slider follows the rod's axial vibration (about 2e-5 m, 8 kHz),
  // which IDA resolves and generalized-alpha's numerical damping removes: 1e-4 m; the midspan
  // deflection (1.8e-3 m at most) agrees within 1e-5 m.
  const fs::path ida = Scratch("ida.csv"), alpha = Scratch("alpha.csv");
  ASSERT_EQ(test::RunExecutable("slider_crank", "--quiet --t-end 0.05 --csv " + ida.string()).exit_code, 0);
  ASSERT_EQ(
      test::RunExecutable("slider_crank", "--quiet --t-end 0.05 --integrator generalized-alpha --csv " + alpha.string())
          .exit_code,
      0);
  const auto a = test::ReadCsv(ida), b = test::ReadCsv(alpha);
  ASSERT_EQ(a.at("t").size(), b.at("t").size());
  double deflection = 0.0;
  for (std::size_t k = 0; k < a.at("t").size(); ++k) {
    EXPECT_NEAR(a.at("slider_x")[k], b.at("slider_x")[k], 1e-4) << a.at("t")[k];
    EXPECT_NEAR(a.at("midspan_deflection")[k], b.at("midspan_deflection")[k], 1e-5) << a.at("t")[k];
    deflection = std::max(deflection, std::abs(a.at("midspan_deflection")[k]));
  }
  EXPECT_GT(deflection, 1e-3);  // the rod bends: the comparison is not of zeros
  fs::remove(ida);
  fs::remove(alpha);
}

TEST(SliderCrankExecutable, DriverWorkIsTheChangeOfKineticPlusElasticEnergy) {
  // W = int tau omega dt by the trapezoidal rule on 1e-6 s samples (the axial vibration's period
  // is 1.2e-4 s); IDA at rtol 1e-7 keeps the balance within 1e-4 of the energy change.
  const fs::path csv = Scratch("energy.csv");
  ASSERT_EQ(
      test::RunExecutable("slider_crank", "--quiet --t-end 0.01 --output-dt 1e-6 --rtol 1e-7 --csv " + csv.string())
          .exit_code,
      0);
  const auto c = test::ReadCsv(csv);
  const std::vector<double>& t = c.at("t");
  double work = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    work += 0.5 * (t[k] - t[k - 1]) * kOmega * (c.at("driver_torque")[k] + c.at("driver_torque")[k - 1]);
  }
  const double change =
      c.at("kinetic").back() + c.at("elastic").back() - c.at("kinetic").front() - c.at("elastic").front();
  EXPECT_GT(std::abs(change), 1.0);
  EXPECT_NEAR(work, change, 1e-4 * std::abs(change));
  fs::remove(csv);
}

TEST(SliderCrankExecutable, BadOptionsExitTwo) {
  const test::CommandResult r = test::RunExecutable("slider_crank", "--omega -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--omega = -1 rad/s: must be > 0"), std::string::npos) << r.err;
}

// The slider-crank with a rigid rod: three rigid bodies, three revolutes about z and a prismatic
// guide. The planar loop of 3-D joints repeats three equations.
const char* const kRigidSliderCrank = R"({
  "version": 2,
  "bodies": [
    {"name": "crank", "type": "rigid", "mass": 0.36, "inertia": [1e-5, 0.000702, 0.000702, 0, 0, 0],
     "position": [0.075, 0, 0], "angular_velocity": [0, 0, 150]},
    {"name": "rod", "type": "rigid", "mass": 0.15, "inertia": [1e-5, 0.001125, 0.001125, 0, 0, 0],
     "position": [0.3, 0, 0], "velocity": [0, 11.25, 0], "angular_velocity": [0, 0, -75]},
    {"name": "slider", "type": "rigid", "mass": 0.075552, "inertia": [1e-5, 1e-5, 1e-5, 0, 0, 0],
     "position": [0.45, 0, 0]}
  ],
  "joints": [
    {"type": "revolute", "name": "pivot", "node": "crank", "point": [0, 0, 0], "axis": [0, 0, 1],
     "angle": {"type": "expression", "f": "150 * t", "df": "150", "ddf": "0"}},
    {"type": "revolute", "node": "rod", "to": "crank", "point": [0.15, 0, 0], "axis": [0, 0, 1]},
    {"type": "revolute", "node": "rod", "to": "slider", "point": [0.45, 0, 0], "axis": [0, 0, 1]},
    {"type": "prismatic", "node": "slider", "point": [0.45, 0, 0], "axis": [1, 0, 0]}
  ],
  "analysis": {"type": "dynamic", "integrator": "ida", "t_end": 0.05, "output_dt": 1e-3, "rtol": 1e-9},
  "outputs": {"probes": [{"type": "position", "name": "slider", "node": "slider"}]}
})";

TEST(SliderCrankModelFile, RigidLoopsRedundantEquationsAreRemovedAndReported) {
  const fs::path dir = Scratch("rigid_model");
  fs::create_directories(dir);
  std::ofstream(dir / "model.json") << kRigidSliderCrank;
  const test::CommandResult v = test::RunExecutable("ancfdae", "validate " + (dir / "model.json").string());
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find("3 redundant equations removed"), std::string::npos) << v.out;
  EXPECT_NE(v.err.find("removed 3 redundant constraint equations"), std::string::npos) << v.err;
  const test::CommandResult r =
      test::RunExecutable("ancfdae", "run " + (dir / "model.json").string() + " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(test::ReadFile(dir / "summary.json"));
  EXPECT_EQ(j["redundant_removed"], 3);
  EXPECT_EQ(j["redundant"].size(), 3u);
  // The mechanism still moves as the rigid slider-crank (IDA at rtol 1e-9).
  const auto c = test::ReadCsv(dir / "probes.csv");
  for (std::size_t k = 0; k < c.at("t").size(); ++k) {
    EXPECT_NEAR(c.at("slider_x")[k], RigidSliderX(kOmega * c.at("t")[k]), 1e-7) << c.at("t")[k];
  }
  // "error" keeps them bad input.
  std::string text = kRigidSliderCrank;
  text.replace(text.find("\"rtol\": 1e-9"), 12, "\"rtol\": 1e-9, \"redundant\": \"error\"");
  std::ofstream(dir / "strict.json") << text;
  const test::CommandResult e = test::RunExecutable("ancfdae", "validate " + (dir / "strict.json").string());
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("is redundant with or conflicts with"), std::string::npos) << e.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ancf
