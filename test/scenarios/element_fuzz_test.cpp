// Regressions found by fuzz/element_cli_fuzzer.cpp: command lines of the element executable that
// once printed a non-finite number or ended other than with exit 2 and one line naming the problem.
#include <string>

#include <gtest/gtest.h>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

// Finding: --perturb 0=1e150 --E 1e300 printed "energy": null (an overflowed inf) with exit 0.
TEST(ElementFuzz, OverflowingResultsAreBadInputNotPrinted) {
  struct Case {
    const char* args;
    const char* fragment;
  };
  const Case cases[] = {
      {"--perturb 0=1e150 --E 1e300", "element: error: internal_force[0] = "},
      {"--rho 1e308 --a0 1e10 --b0 1e10", "element: error: mass[0][0] = inf (SI units)"},
      {"--perturb 12=1e200", "element: error: internal_force[0] = "},
  };
  for (const Case& c : cases) {
    const test::CommandResult r = test::RunExecutable("element", c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_EQ(r.out, "") << c.args;
    EXPECT_EQ(r.err.find(c.fragment), 0u) << c.args << " -> " << r.err;
    EXPECT_NE(r.err.find(" is not finite (floating-point overflow): the magnitudes of --length, --a0, --a1, --b0, "
                         "--b1, --E, --rho, --gravity and --perturb are out of the range of doubles\n"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line expected: " << r.err;
  }
  // Large but finite results are still printed.
  EXPECT_EQ(test::RunExecutable("element", "--perturb 0=1e10 --E 1e20").exit_code, 0);
}

}  // namespace
}  // namespace ancf
