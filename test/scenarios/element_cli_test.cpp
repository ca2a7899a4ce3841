// The element executable: JSON keys and values, --perturb, and bad arguments (exit 2, one line
// naming the option).
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

TEST(ElementExecutable, DefaultsPrintTheMatricesOfThePaperElement) {
  const test::CommandResult r = test::RunExecutable("element", "");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"mass", "gravity_force", "internal_force", "stiffness", "energy", "input"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["input"]["taper"], "II");
  EXPECT_EQ(j["mass"].size(), 24u);
  EXPECT_EQ(j["stiffness"][3].size(), 24u);
  // Total gravity force along y: m g with m = 3.40167 kg (docs/validation.md, section 1.3), g = -9.81.
  double fy = j["gravity_force"][1].get<double>() + j["gravity_force"][13].get<double>();
  EXPECT_NEAR(fy, -9.81 * 3.401666666666667, 1e-10);
  EXPECT_EQ(j["energy"].get<double>(), 0.0);
}

TEST(ElementExecutable, PerturbationStoresEnergyAndForce) {
  const test::CommandResult r = test::RunExecutable("element", "--taper I --perturb 12=0.001 --perturb 3=0.001");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["energy"].get<double>(), 0.0);
  // Stretching node B along x pulls it back: f_x(B) > 0 (f = dU/de), and node A the other way.
  EXPECT_GT(j["internal_force"][12].get<double>(), 0.0);
  EXPECT_LT(j["internal_force"][0].get<double>(), 0.0);
  EXPECT_EQ(j["input"]["perturb"].size(), 2u);
}

TEST(ElementExecutable, BadArgumentsExitTwoWithOneLineNamingTheOption) {
  struct Case {
    const char* args;
    const char* fragment;
  };
  const Case cases[] = {
      {"--a1 -0.01", "a1 = -0.01 m"},
      {"--length 0", "--length = 0 m"},
      {"--length abc", "--length"},
      {"--taper III", "taper = 'III'"},
      {"--nu 0.5", "nu = 0.5"},
      {"--E nan", "--E"},
      {"--gravity 1,2", "--gravity"},
      {"--quadrature 0,2,2", "nx = 0"},
      {"--perturb 24=0.1", "--perturb 24=0.1"},
      {"--damping -1", "damping = -1 s"},
      {"--json /nonexistent-dir/out.json", "--json /nonexistent-dir/out.json"},
      {"--no-such-option", "--no-such-option"},
  };
  for (const Case& c : cases) {
    const test::CommandResult r = test::RunExecutable("element", c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line expected: " << r.err;
  }
}

TEST(ElementExecutable, HelpShowsUnitsAndDefaultsAndVersionExitsZero) {
  const test::CommandResult help = test::RunExecutable("element", "--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("[m] element length (default 1)"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("[Pa] Young's modulus (default 2.1e+11)"), std::string::npos);
  const test::CommandResult version = test::RunExecutable("element", "--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_FALSE(version.out.empty());
}

}  // namespace
}  // namespace ancf
