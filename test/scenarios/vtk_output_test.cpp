// ParaView output read back with the VTK library itself (Debian python3-vtk9, through
// test/io/check_vtk.py): point and cell counts (points shared between slices, elements and a
// ring's ends), hexahedra, body and element ids, rigid bodies' boxes, and the tip displacement
// against the engine's own CSV and JSON output.
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
  // 4 elements x 4 slices + 1 shared slices x 4 corners = 68 points, 4 x 4 = 16 hexahedra; the
  // last cell's far face is the tip section, whose mean displacement is the tip node's: CSV tip
  // minus (1, 0, 0).
  const std::vector<double> row = LastCsvRow(test::ReadFile(csv));
  std::ostringstream args;
  args.precision(17);
  args << (dir / "pendulum_2.vtu").string() << " 68 16 " << row[1] - 1.0 << " " << row[2] << " " << row[3] << " 1e-9";
  EXPECT_EQ(CheckVtk(args.str()), 0);
  std::filesystem::remove_all(dir);
}

TEST(VtkOutput, ModeShapesAndStaticRunsReadBackWithVtk) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ancfdae_vtk_modal_test";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(test::RunExecutable("modal", "--elements 2 --modes 3 --vtk " + dir.string()).exit_code, 0);
  // Counts only (the shape values are checked through the engine's modal tests): (2 x 4 + 1) x 4
  // points, 8 cells; a huge tolerance disables the value check.
  EXPECT_EQ(CheckVtk((dir / "modal_2_mode1.vtu").string() + " 36 8 0 0 0 1e30"), 0);
  ASSERT_EQ(test::RunExecutable("clamped_beam", "--elements 4 --vtk " + dir.string()).exit_code, 0);
  EXPECT_EQ(CheckVtk((dir / "clamped_beam_4_0.vtu").string() + " 68 16 0 0 0 1e-15"), 0);
  std::filesystem::remove_all(dir);
}

TEST(VtkOutput, ModelFileRunWritesTheSeries) {
  // examples/double_pendulum.json: two 4-element beams (68 points each: bodies share no points),
  // outputs.vtk = "vtk".
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ancfdae_vtk_runner_test";
  std::filesystem::remove_all(dir);
  const test::CommandResult r = test::RunExecutable(
      "ancfdae", "run " + std::string(ANCFDAE_SOURCE_DIR) + "/examples/double_pendulum.json --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "vtk" / "dynamic.pvd"));
  EXPECT_EQ(CheckVtk((dir / "vtk" / "dynamic_0.vtu").string() + " 136 32 0 0 0 1e-15 --bodies 2"), 0);
  std::filesystem::remove_all(dir);
}

TEST(VtkOutput, MechanismAndCurvedBodyReadBackWithVtk) {
  // The slider-crank: the rod's 8 elements ((8 x 4 + 1) x 4 = 132 points, 32 cells) and the
  // crank's and slider's boxes (8 points, 1 cell each), three bodies.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ancfdae_vtk_mechanism_test";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(test::RunExecutable("slider_crank",
                                "--integrator hht --t-end 0.002 --output-dt 0.001 --quiet --vtk " + dir.string())
                .exit_code,
            0);
  EXPECT_TRUE(std::filesystem::exists(dir / "slider_crank.pvd"));
  EXPECT_EQ(CheckVtk((dir / "slider_crank_2.vtu").string() + " 148 34 0 0 0 1e30 --rigid 2 --bodies 3"), 0);
  // The bend: 8 curved elements, the tip's displacement as the summary reports it.
  const test::CommandResult bend =
      test::RunExecutable("bent_cantilever", "--elements 8 --load 300 --json - --vtk " + dir.string());
  ASSERT_EQ(bend.exit_code, 0) << bend.err;
  const std::string json = bend.out;
  const std::size_t at = json.find("\"tip_displacement\"");
  ASSERT_NE(at, std::string::npos);
  std::vector<double> u;
  std::stringstream numbers(json.substr(json.find('[', at) + 1, json.find(']', at) - json.find('[', at) - 1));
  for (std::string cell; std::getline(numbers, cell, ',');) u.push_back(std::stod(cell));
  ASSERT_EQ(u.size(), 3u);
  std::ostringstream args;
  args.precision(17);
  args << (dir / "bent_cantilever_8_300_1.vtu").string() << " 132 32 " << u[0] << " " << u[1] << " " << u[2]
       << " 1e-9 --rigid 0 --bodies 1";
  EXPECT_EQ(CheckVtk(args.str()), 0);
  // A closed ring of 16 elements: its last slice is its first, 16 x 4 x 4 = 256 points.
  const std::filesystem::path ring = dir / "ring.json";
  std::ofstream(ring) << R"({"materials": [{"name": "steel", "E": 2.1e11, "nu": 0, "rho": 7850}],
    "bodies": [{"name": "ring", "material": "steel", "start": [1, 0, 0], "axis": [0, 1, 0], "y_axis": [-1, 0, 0],
                "shape": {"type": "arc", "radius": 1, "angle": 6.283185307179586, "normal": [0, 0, 1]},
                "elements": 16, "section": {"a0": 0.01, "a1": 0.01, "b0": 0.03, "b1": 0.03}}],
    "joints": [], "analysis": {"type": "modal", "modes": 8}, "outputs": {"vtk": "vtk"}})";
  ASSERT_EQ(test::RunExecutable("ancfdae", "run " + ring.string() + " --out " + (dir / "ring").string()).exit_code, 0);
  EXPECT_EQ(CheckVtk((dir / "ring" / "vtk" / "modal_mode7.vtu").string() + " 256 64 0 0 0 1e30 --bodies 1"), 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ancf
