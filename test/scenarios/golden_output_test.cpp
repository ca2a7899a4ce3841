// Stored outputs: each case of test/golden/commands.txt runs an executable as a user would and
// compares its output file with the stored copy test/golden/<name>.<ext>. Cells must be equal as
// text; a number that differs must agree within round-off, kRoundoff relative to the largest
// magnitude of its column (CSV) or key (JSON), so that a change of summation order passes and a
// change of physics fails. That holds in the build the copies came from (test/golden/build.txt:
// compiler, build type, native); another compiler or optimization level contracts and orders
// floating-point operations differently, and there the numbers are compared within
// kOtherBuildTolerance. Wall-clock values and the model's path are not compared.
// ANCFDAE_UPDATE_GOLDEN=1 rewrites the stored copies (and build.txt) from the current build.
// The executables run with the element kernel's baseline copy (ANCFDAE_ISA=sse2 in a portable
// build), which computes the same on every x86-64 CPU; the other copies agree with it within
// round-off (test ElementKernel).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/element/kernel.hpp"
#include "test/support/run_command.hpp"

namespace ancf {
namespace {

namespace fs = std::filesystem;

const fs::path kGoldenDir = fs::path(ANCFDAE_SOURCE_DIR) / "test" / "golden";

// Relative round-off bound [-]: a few hundred eps, far below any tolerance of the solvers
// (1e-6 .. 1e-10), so a changed iteration count or a changed equation shows.
constexpr double kRoundoff = 1e-12;
// Relative bound in another build [-]: g++ -O3 and clang -O1 (the sanitizer build) differ by at
// most 9.3e-11 of the column scale on these cases (the damped enhanced pendulum's total energy,
// which cancels to 1e-4 of its parts); 1e-6 still shows a changed equation.
constexpr double kOtherBuildTolerance = 1e-6;

// Whether this is the build the stored outputs came from.
bool ReferenceBuild() {
  std::string stored = test::ReadFile(kGoldenDir / "build.txt");
  while (!stored.empty() && (stored.back() == '\n' || stored.back() == ' ')) stored.pop_back();
  return stored == ANCFDAE_BUILD_ID;
}

// Columns and keys that are not results: wall time and the model file's path.
bool Ignored(const std::string& name) { return name == "seconds" || name == "wall_seconds" || name == "model"; }

// Magnitude below which a column is compared on an absolute scale of 1 in its SI unit: energy
// shares of a mode (fractions of 1) and constraint violations (lengths of a 1 m model), whose
// values are round-off themselves.
double ScaleFloor(const std::string& name) {
  static const std::vector<std::string> unit_scale = {"axial",   "bending_y", "bending_z",
                                                      "torsion", "phi_max",   "phi_dot_max"};
  return std::find(unit_scale.begin(), unit_scale.end(), name) != unit_scale.end() ? 1.0 : 0.0;
}

struct Case {
  std::string name, exe, args, file;
};

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t") - begin + 1);
}

std::vector<Case> Cases() {
  std::vector<Case> cases;
  std::ifstream in(kGoldenDir / "commands.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string f; std::getline(cells, f, '|');) fields.push_back(Trim(f));
    if (fields.size() == 4) cases.push_back({fields[0], fields[1], fields[2], fields[3]});
  }
  return cases;
}

// Named values of a file in order: CSV cells as "row:column", JSON leaves by their path; each
// with the name of its column or key (for the scale and the ignore list).
struct Cell {
  std::string where, column, text;
};

std::vector<Cell> CsvCells(const std::string& text) {
  std::vector<Cell> cells;
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  for (int row = 0; std::getline(in, line); ++row) {
    std::istringstream fields(line);
    std::vector<std::string> values;
    for (std::string f; std::getline(fields, f, ',');) values.push_back(f);
    if (row == 0) header = values;
    for (std::size_t c = 0; c < values.size(); ++c) {
      const std::string column = c < header.size() ? header[c] : "?";
      cells.push_back({"row " + std::to_string(row) + " " + column, row == 0 ? "header" : column, values[c]});
    }
  }
  return cells;
}

void JsonCells(const nlohmann::json& j, const std::string& path, const std::string& key, std::vector<Cell>& cells) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) JsonCells(it.value(), path + "." + it.key(), it.key(), cells);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) JsonCells(j[i], path + "[" + std::to_string(i) + "]", key, cells);
  } else {
    cells.push_back({path, key, j.is_string() ? j.get<std::string>() : j.dump()});
  }
}

std::vector<Cell> Cells(const std::string& file, const std::string& text) {
  if (file.ends_with(".csv")) return CsvCells(text);
  std::vector<Cell> cells;
  JsonCells(nlohmann::json::parse(text), "", "", cells);
  return cells;
}

bool Number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

// gtest prints a case by its name instead of its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class GoldenOutput : public ::testing::TestWithParam<Case> {};

TEST_P(GoldenOutput, MatchesTheStoredOutput) {
  const Case& c = GetParam();
  const fs::path out = fs::temp_directory_path() / ("ancfdae_golden_" + c.name);
  fs::remove_all(out);
  fs::create_directories(out);
  std::string args = c.args;
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{OUT}", out.string()},
                                   std::pair<std::string, std::string>{"{SRC}", ANCFDAE_SOURCE_DIR}}) {
    for (std::size_t at = args.find(key); at != std::string::npos; at = args.find(key))
      args.replace(at, key.size(), value);
  }
  ::setenv("ANCFDAE_ISA", std::string(kernel::Kernels().back().kernel->isa).c_str(), 1);  // the baseline: last
  const test::CommandResult r = test::RunExecutable(c.exe, args);
  ::unsetenv("ANCFDAE_ISA");
  ASSERT_EQ(r.exit_code, 0) << c.exe << " " << args << "\n" << r.err;
  const std::string produced = test::ReadFile(out / c.file);
  const fs::path stored_path = kGoldenDir / (c.name + fs::path(c.file).extension().string());
  if (std::getenv("ANCFDAE_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(stored_path, std::ios::binary) << produced;
    std::ofstream(kGoldenDir / "build.txt") << ANCFDAE_BUILD_ID << "\n";
    fs::remove_all(out);
    GTEST_SKIP() << "rewrote " << stored_path;
  }
  ASSERT_TRUE(fs::exists(stored_path)) << stored_path;
  const std::vector<Cell> expected = Cells(c.file, test::ReadFile(stored_path));
  const std::vector<Cell> actual = Cells(c.file, produced);
  ASSERT_EQ(actual.size(), expected.size()) << c.name << ": different number of values";
  // Column scales: the largest magnitude of each column or key in the stored output.
  std::map<std::string, double> scale;
  for (const Cell& e : expected) {
    double v = 0.0;
    if (Number(e.text, v)) scale[e.column] = std::max({scale[e.column], std::abs(v), ScaleFloor(e.column)});
  }
  const double tolerance = ReferenceBuild() ? kRoundoff : kOtherBuildTolerance;
  int differing = 0, beyond = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Cell& e = expected[i];
    const Cell& a = actual[i];
    ASSERT_EQ(a.where, e.where) << c.name << ": the outputs have different layouts";
    if (Ignored(e.column) || a.text == e.text) continue;
    ++differing;
    double x = 0.0, y = 0.0;
    const bool numbers = Number(e.text, x) && Number(a.text, y);
    if (numbers && std::abs(x - y) <= tolerance * std::max({std::abs(x), std::abs(y), scale[e.column]})) continue;
    ++beyond;
    ADD_FAILURE() << c.name << " " << e.where << ": stored " << e.text << ", now " << a.text;
  }
  if (differing > 0)
    std::cout << c.name << ": " << differing << " values differ in the last digits, " << beyond
              << " beyond round-off\n";
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Cases, GoldenOutput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

TEST(GoldenOutputCases, CoverEveryScenarioAndExample) { EXPECT_GE(Cases().size(), 12u); }

}  // namespace
}  // namespace ancf
