// ParaView output read back with the VTK library itself (Debian python3-vtk9, through
// test/io/check_vtk.py): point and cell counts, hexahedra, and the tip displacement against the
// engine's own CSV output.
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

const std::string kChecker = std::string(ANCFDAE_SOURCE_DIR) + "/test/io/check_vtk.py";

int CheckVtk(const std::string& args) {
  const int status = std::system(("/usr/bin/python3 " + kChecker + " " + args).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<double> LastCsvRow(const std::string& text) {
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  std::vector<double> values;
  std::stringstream row(last);
  for (std::string cell; std::getline(row, cell, ',');) values.push_back(std::stod(cell));
  return values;
}

TEST(VtkOutput, PendulumFramesReadBackWithVtk) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ancfdae_vtk_test";
  std::filesystem::remove_all(dir);
  const std::string csv = (dir / "p.csv").string();
  std::filesystem::create_directories(dir);
  const test::CommandResult r =
      test::RunExecutable("pendulum", "--integrator generalized-alpha --t-end 0.1 --output-dt 0.05 --quiet --vtk " +
                                          dir.string() + " --csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "pendulum.pvd"));
  // 4 elements x 5 slices x 4 corners = 80 points, 4 x 4 = 16 hexahedra; the last four points are
  // the tip section, whose mean displacement is the tip node's: CSV tip minus (1, 0, 0).
  const std::vector<double> row = LastCsvRow(test::ReadFile(csv));
  std::ostringstream args;
  args.precision(17);
  args << (dir / "pendulum_2.vtu").string() << " 80 16 " << row[1] - 1.0 << " " << row[2] << " " << row[3] << " 1e-9";
  EXPECT_EQ(CheckVtk(args.str()), 0);
  std::filesystem::remove_all(dir);
}

TEST(VtkOutput, ModeShapesAndStaticRunsReadBackWithVtk) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ancfdae_vtk_modal_test";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(test::RunExecutable("modal", "--elements 2 --modes 3 --vtk " + dir.string()).exit_code, 0);
  // Counts only (the shape values are checked through the engine's modal tests): 2 x 5 x 4
  // points, 8 cells; a huge tolerance disables the value check.
  EXPECT_EQ(CheckVtk((dir / "modal_2_mode1.vtu").string() + " 40 8 0 0 0 1e30"), 0);
  ASSERT_EQ(test::RunExecutable("clamped_beam", "--elements 4 --vtk " + dir.string()).exit_code, 0);
  EXPECT_EQ(CheckVtk((dir / "clamped_beam_4_0.vtu").string() + " 80 16 0 0 0 1e-15"), 0);
  std::filesystem::remove_all(dir);
}

TEST(VtkOutput, ModelFileRunWritesTheSeries) {
  // examples/double_pendulum.json: two 4-element beams, outputs.vtk = "vtk".
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ancfdae_vtk_runner_test";
  std::filesystem::remove_all(dir);
  const test::CommandResult r = test::RunExecutable(
      "ancfdae", "run " + std::string(ANCFDAE_SOURCE_DIR) + "/examples/double_pendulum.json --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "vtk" / "dynamic.pvd"));
  EXPECT_EQ(CheckVtk((dir / "vtk" / "dynamic_0.vtu").string() + " 160 32 0 0 0 1e-15"), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ancf
