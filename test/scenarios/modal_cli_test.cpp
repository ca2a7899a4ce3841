// The modal executable: the paper comparison by default (JSON keys, one scale factor, every
// row within 2e-4), CSV rows, other supports, and bad options (exit 2).
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

TEST(ModalExecutable, DefaultsCompareWithThePapersTable) {
  for (const char* taper : {"I", "II"}) {
    const test::CommandResult r = test::RunExecutable("modal", std::string("--taper ") + taper + " --json -");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["scenario"], "modal");
    ASSERT_EQ(j["runs"].size(), 2u);
    EXPECT_EQ(j["runs"][0]["modes"].size(), 12u);
    const nlohmann::json& mode = j["runs"][1]["modes"][0];
    for (const char* key : {"index", "kind", "frequency_hz", "omega_rad_s", "energy_split"})
      EXPECT_TRUE(mode.contains(key)) << key;
    EXPECT_TRUE(mode["energy_split"].contains("bending_y"));
    const nlohmann::json& cmp = j["paper_comparison"];
    EXPECT_NEAR(cmp["scale"].get<double>(), 0.010190, 2e-5);
    ASSERT_EQ(cmp["rows"].size(), 10u) << taper;
    for (const nlohmann::json& row : cmp["rows"]) {
      EXPECT_LT(std::abs(row["relative_difference"].get<double>()), 2e-4) << taper << " " << row.dump();
    }
  }
}

TEST(ModalExecutable, OtherSupportsAndCsv) {
  const std::string csv = (std::filesystem::temp_directory_path() / "ancfdae_modal_test.csv").string();
  const test::CommandResult r =
      test::RunExecutable("modal", "--supports free-free --elements 4 --modes 8 --csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("paper Table 1"), std::string::npos) << "no comparison for other supports";
  const std::string text = test::ReadFile(csv);
  EXPECT_EQ(
      text.rfind("elements,taper,index,kind,frequency_hz,omega_rad_s,axial,bending_y,bending_z,torsion,growth_rate\n",
                 0),
      0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 9);
  EXPECT_NE(text.find(",rigid,"), std::string::npos);
  std::filesystem::remove(csv);
}

TEST(ModalExecutable, BadOptionsExitTwo) {
  struct Case {
    const char* args;
    const char* fragment;
  };
  const Case cases[] = {{"--supports hinged", "--supports = 'hinged'"},
                        {"--modes 0", "--modes = 0"},
                        {"--solver arpack", "--solver = 'arpack'"},
                        {"--elements -3", "elements = -3"},
                        {"--a0 0", "a0 = 0 m"}};
  for (const Case& c : cases) {
    const test::CommandResult r = test::RunExecutable("modal", c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << " -> " << r.err;
  }
}

}  // namespace
}  // namespace ancf
