// The same input gives bitwise-identical results: each scenario run twice, its CSV output
// compared byte for byte (clamped_beam without its wall-time column).
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

std::string RunTwiceAndRead(const std::string& exe, const std::string& args, const std::string& name,
                            std::string& first) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  std::string texts[2];
  for (int k = 0; k < 2; ++k) {
    const std::string csv = (dir / ("ancfdae_determinism_" + name + std::to_string(k) + ".csv")).string();
    const test::CommandResult r = test::RunExecutable(exe, args + " --csv " + csv);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    texts[k] = test::ReadFile(csv);
    std::filesystem::remove(csv);
  }
  first = texts[0];
  return texts[1];
}

// Drops the given 0-based column from every CSV line.
std::string WithoutColumn(const std::string& text, int column) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string cell, kept;
    for (int c = 0; std::getline(cells, cell, ','); ++c) {
      if (c != column) kept += cell + ",";
    }
    out += kept + "\n";
  }
  return out;
}

TEST(Determinism, ScenariosGiveBitwiseIdenticalOutput) {
  std::string first;
  std::string second = RunTwiceAndRead("pendulum", "--integrator generalized-alpha --t-end 0.2 --quiet", "p", first);
  EXPECT_EQ(first, second) << "pendulum (generalized-alpha)";
  second = RunTwiceAndRead("pendulum", "--E 2.1e8 --t-end 0.1 --quiet", "pi", first);
  EXPECT_EQ(first, second) << "pendulum (IDA)";
  second = RunTwiceAndRead("modal", "--elements 4,10", "m", first);
  EXPECT_EQ(first, second) << "modal";
  second = RunTwiceAndRead("clamped_beam", "--elements 2,8", "c", first);
  constexpr int kSecondsColumn = 14;  // elements,dofs,tip_x..z,ux..uz,rx..rz,relative_error,newton,load_steps,seconds
  EXPECT_EQ(WithoutColumn(first, kSecondsColumn), WithoutColumn(second, kSecondsColumn)) << "clamped_beam";
  EXPECT_FALSE(first.empty());
}

TEST(Determinism, ThreadCountDoesNotChangeAnyBit) {
  // 256 elements: two colour classes of 128, above the parallel threshold of 64, so the element
  // loops do run on two threads with --threads 2.
  const std::string args = "--elements 256 --integrator hht --t-end 0.01 --output-dt 0.002 --quiet";
  std::string one, two;
  RunTwiceAndRead("pendulum", args + " --threads 1", "t1", one);
  RunTwiceAndRead("pendulum", args + " --threads 2", "t2", two);
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, two) << "pendulum, 1 vs 2 threads";
}

}  // namespace
}  // namespace ancf
