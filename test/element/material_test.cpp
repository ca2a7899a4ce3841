// Validation of sections and materials: every invalid value is rejected with a message naming
// the parameter, its value and its unit.
#include "engine/element/material.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "engine/element/shape_functions.hpp"

namespace ancf {
namespace {

template <class T>
std::string MessageOf(const T& value) {
  try {
    Validate(value);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SectionValidation, RejectsNonPositiveAndNonFiniteSides) {
  struct Case {
    Section section;
    const char* fragment;
  };
  const Case cases[] = {
      {{-0.01, 0.03, 0.01, 0.03}, "a0 = -0.01 m"},
      {{0.01, 0.0, 0.01, 0.03}, "a1 = 0 m"},
      {{0.01, 0.03, kNaN, 0.03}, "b0 = nan m"},
      {{0.01, 0.03, 0.01, kInf}, "b1 = inf m"},
  };
  for (const Case& c : cases) {
    const std::string msg = MessageOf(c.section);
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << "message: '" << msg << "'";
  }
  EXPECT_EQ(MessageOf(Section{0.01, 0.03, 0.02, 0.04}), "");
}

TEST(MaterialValidation, RejectsEachInvalidParameter) {
  struct Case {
    Material material;
    const char* fragment;
  };
  const Case cases[] = {
      {{0.0, 0.3, 7850, 0}, "E = 0 Pa"},
      {{-1.0, 0.3, 7850, 0}, "E = -1 Pa"},
      {{kNaN, 0.3, 7850, 0}, "E = nan Pa"},
      {{2.1e11, 0.5, 7850, 0}, "nu = 0.5"},
      {{2.1e11, -0.1, 7850, 0}, "nu = -0.1"},
      {{2.1e11, 0.3, 0.0, 0}, "rho = 0 kg/m3"},
      {{2.1e11, 0.3, 7850, -1e-3}, "damping = -0.001 s"},
      {{2.1e11, 0.3, kInf, 0}, "rho = inf kg/m3"},
  };
  for (const Case& c : cases) {
    const std::string msg = MessageOf(c.material);
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << "message: '" << msg << "'";
  }
  EXPECT_EQ(MessageOf(Material{}), "");
  EXPECT_EQ(MessageOf(Material{1e9, 0.0, 1000, 0.01}), "");
}

TEST(TaperNames, RoundTripAndRejectUnknown) {
  for (Taper t : {Taper::kI, Taper::kII, Taper::kIIConsistent}) EXPECT_EQ(ParseTaper(ToString(t)), t);
  try {
    ParseTaper("III");
    FAIL() << "III accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'III'"), std::string::npos) << e.what();
  }
}

TEST(MaterialLame, MatchesClosedForm) {
  const Material m{2.1e11, 0.3, 7850, 0};
  EXPECT_DOUBLE_EQ(m.mu(), 2.1e11 / 2.6);
  EXPECT_DOUBLE_EQ(m.lambda(), 2.1e11 * 0.3 / (1.3 * 0.4));
}

}  // namespace
}  // namespace ancf
