// Time functions: every kind's first and second derivative against central differences of the
// one below it, the end conditions of the smooth step, the C1 table through its knots, parsed
// expressions against the closed forms they write, and the checks of their parameters; and the
// model-file form of each kind read back as written.
#include "engine/model/time_function.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/base/errors.hpp"
#include "engine/io/model_file.hpp"

namespace ancf {
namespace {

// Central-difference step in t [s] and the relative tolerance of the quotient on the scale of
// the function's largest derivative (truncation h^2 f''', round-off eps |f| / h).
constexpr double kFdStep = 1e-5;
constexpr double kFdRelTolerance = 1e-6;
// Bound on round-off of values of order one [-].
constexpr double kRoundoff = 1e-13;
// Round-off of sin(w t) from rounding its argument, per radian of argument [-]: muparser and the
// closed form group the product 2 pi nu t differently (a few eps per radian).
constexpr double kArgumentRoundoff = 1e-15;

// Rate against a central difference of Value and Acceleration against one of Rate, at times
// away from the kinks listed.
void CheckDerivatives(const TimeFunction& f, const std::vector<double>& times, double rate_scale,
                      double acceleration_scale) {
  for (double t : times) {
    const double rate = (f.Value(t + kFdStep) - f.Value(t - kFdStep)) / (2 * kFdStep);
    const double acceleration = (f.Rate(t + kFdStep) - f.Rate(t - kFdStep)) / (2 * kFdStep);
    EXPECT_NEAR(f.Rate(t), rate, kFdRelTolerance * rate_scale) << f.Describe() << " at t = " << t;
    EXPECT_NEAR(f.Acceleration(t), acceleration, kFdRelTolerance * acceleration_scale)
        << f.Describe() << " at t = " << t;
  }
}

TEST(TimeFunction, HarmonicDerivativesAndValues) {
  const TimeFunction f = TimeFunction::Harmonic(0.3, 2.5, 0.4, 1.1);
  const double w = 2.0 * std::numbers::pi * 2.5;
  EXPECT_NEAR(f.Value(0.0), 1.1 + 0.3 * std::sin(0.4), kRoundoff);
  EXPECT_NEAR(f.Value(0.37), 1.1 + 0.3 * std::sin(w * 0.37 + 0.4), kRoundoff);
  CheckDerivatives(f, {0.0, 0.13, 0.5, 1.7}, 0.3 * w, 0.3 * w * w);
  EXPECT_EQ(f.Describe(), "harmonic(0.3,2.5 Hz,0.4 rad,1.1)");
}

TEST(TimeFunction, SmoothStepStartsAndEndsAtRest) {
  const TimeFunction f = TimeFunction::SmoothStep(0.5, 2.5);
  EXPECT_EQ(f.Value(0.5), 0.0);
  EXPECT_EQ(f.Value(2.5), 1.0);
  EXPECT_NEAR(f.Value(1.5), 0.5, kRoundoff);
  for (double t : {0.0, 0.5, 2.5, 3.0}) {
    EXPECT_EQ(f.Rate(t), 0.0) << t;
    EXPECT_EQ(f.Acceleration(t), 0.0) << t;
  }
  // Monotone, with f' and f'' continuous at the ends (they tend to zero there).
  double last = 0.0;
  for (int i = 1; i <= 100; ++i) {
    const double v = f.Value(0.5 + 0.02 * i);
    EXPECT_GE(v, last);
    last = v;
  }
  EXPECT_LT(std::abs(f.Rate(0.5 + 1e-6)), 1e-10);
  EXPECT_LT(std::abs(f.Acceleration(2.5 - 1e-6)), 1e-4);
  CheckDerivatives(f, {0.7, 1.2, 1.5, 2.3}, 1.0, 2.0);
}

TEST(TimeFunction, TableIsC1ThroughItsKnots) {
  const std::vector<double> t = {0.0, 0.5, 1.5, 2.0, 3.5}, v = {0.0, 1.0, 0.5, 0.8, 0.2};
  const TimeFunction f = TimeFunction::Table(t, v);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(f.Value(t[i]), v[i], kRoundoff) << i;
  // Held at the end values outside the table.
  EXPECT_EQ(f.Value(-1.0), 0.0);
  EXPECT_EQ(f.Value(9.0), 0.2);
  EXPECT_EQ(f.Rate(9.0), 0.0);
  // The slope is continuous at the interior knots.
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    EXPECT_NEAR(f.Rate(t[i] - 1e-9), f.Rate(t[i] + 1e-9), 1e-6) << "knot " << i;
  }
  CheckDerivatives(f, {0.2, 0.9, 1.7, 2.6, 3.2}, 10.0, 50.0);
  // Linear data are reproduced exactly.
  const TimeFunction line = TimeFunction::Table({0.0, 1.0, 3.0}, {1.0, 3.0, 7.0});
  for (double s : {0.0, 0.4, 1.0, 2.2, 3.0}) EXPECT_NEAR(line.Value(s), 1.0 + 2.0 * s, kRoundoff) << s;
  EXPECT_NEAR(line.Rate(2.2), 2.0, kRoundoff);
  EXPECT_NEAR(line.Acceleration(2.2), 0.0, kRoundoff);
}

TEST(TimeFunction, ExpressionsEvaluateAsWrittenWithGivenOrDifferencedDerivatives) {
  const double w = 2.0 * std::numbers::pi * 3.0;
  const TimeFunction harmonic = TimeFunction::Harmonic(0.5, 3.0, 0.0, 0.0);
  const TimeFunction given =
      TimeFunction::Expression("0.5*sin(2*_pi*3*t)", "0.5*2*_pi*3*cos(2*_pi*3*t)", "-0.5*(2*_pi*3)^2*sin(2*_pi*3*t)");
  const TimeFunction differenced = TimeFunction::Expression("0.5*sin(2*_pi*3*t)");
  for (double t : {0.0, 0.11, 0.4, 2.3}) {
    const double bound = kRoundoff + kArgumentRoundoff * w * t;
    EXPECT_NEAR(given.Value(t), harmonic.Value(t), bound) << t;
    EXPECT_NEAR(given.Rate(t), harmonic.Rate(t), bound * w) << t;
    EXPECT_NEAR(given.Acceleration(t), harmonic.Acceleration(t), bound * w * w) << t;
    // Differences: eps^(2/3) relative for f', eps^(1/2) for f'' (the documented steps).
    EXPECT_NEAR(differenced.Rate(t), harmonic.Rate(t), 1e-8 * w) << t;
    EXPECT_NEAR(differenced.Acceleration(t), harmonic.Acceleration(t), 1e-5 * w * w) << t;
  }
  EXPECT_EQ(given.Describe(), "expression(0.5*sin(2*_pi*3*t))");
  // pi and _pi carry the double's digits (muparser's own _pi has 12).
  EXPECT_EQ(TimeFunction::Expression("pi").Value(0.0), std::numbers::pi);
  EXPECT_EQ(TimeFunction::Expression("_pi").Value(0.0), std::numbers::pi);
  EXPECT_EQ(TimeFunction::Expression("_e").Value(0.0), std::numbers::e);
  // A copy shares the parsed expression and evaluates the same.
  const TimeFunction copy = given;
  EXPECT_EQ(copy.Value(0.4), given.Value(0.4));
}

TEST(TimeFunction, BadParametersNameTheirKey) {
  const auto key_of = [](const auto& make) {
    try {
      Validate(make());
    } catch (const InvalidParameter& e) {
      return e.key() + ": " + e.what();
    }
    return std::string();
  };
  EXPECT_EQ(key_of([] { return TimeFunction::Harmonic(1.0, -2.0, 0.0, 0.0); }),
            "frequency: frequency = -2 Hz: must be >= 0");
  EXPECT_NE(key_of([] { return TimeFunction::SmoothStep(1.0, 1.0); }).find("t1: t1 = 1 s: must be > t0 = 1 s"),
            std::string::npos);
  EXPECT_NE(key_of([] {
              return TimeFunction::Table({0.0, 2.0, 1.0}, {0.0, 1.0, 2.0});
            }).find("t[2]: t[2] = 1 s"),
            std::string::npos);
  EXPECT_NE(key_of([] { return TimeFunction::Table({0.0}, {0.0}); }).find("t: table t has 1 times"), std::string::npos);
  EXPECT_NE(key_of([] {
              return TimeFunction::Table({0.0, 1.0}, {0.0, std::nan("")});
            }).find("f[1]: f[1] = nan"),
            std::string::npos);
  try {
    TimeFunction::Expression("sin(t", "");
    ADD_FAILURE() << "a syntax error was accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.key(), "f");
    EXPECT_NE(std::string(e.what()).find("expression f = 'sin(t'"), std::string::npos) << e.what();
  }
}

TEST(TimeFunction, EveryKindReadsBackFromAModelFileAsWritten) {
  const std::string base = R"({
  "materials": [{"name": "steel", "E": 2.1e11, "nu": 0.3, "rho": 7850}],
  "bodies": [{"name": "beam", "material": "steel", "length": 1, "elements": 2,
              "section": {"a0": 0.01, "a1": 0.01, "b0": 0.01, "b1": 0.01}}],
  "joints": [{"type": "clamp", "node": "beam:start"}],
  "loads": [{"type": "force", "node": "beam:end", "force": [0, -1, 0], "function": FUNCTION}],
  "analysis": {"type": "dynamic", "integrator": "hht", "t_end": 0.01, "output_dt": 0.01}
})";
  const std::vector<std::string> functions = {
      R"({"type": "harmonic", "amplitude": 2, "frequency": 5, "phase": 0.1, "offset": 0.5})",
      R"({"type": "smooth-step", "t0": 0, "t1": 0.2})", R"({"type": "table", "t": [0, 0.1, 0.3], "f": [0, 1, 0.5]})",
      R"json({"type": "expression", "f": "1 - exp(-t/0.01)", "df": "exp(-t/0.01)/0.01"})json"};
  for (const std::string& function : functions) {
    std::string text = base;
    text.replace(text.find("FUNCTION"), 8, function);
    const ModelFile file = ReadModelFileText(text);
    const nlohmann::ordered_json written = WriteModelFile(file);
    EXPECT_EQ(WriteModelFile(ReadModelFile(written)), written) << function;
    const BuiltModel first = BuildModel(file), second = BuildModel(ReadModelFile(written));
    const TimeFunction& f = first.model.forces()[0].f;
    const TimeFunction& g = second.model.forces()[0].f;
    EXPECT_EQ(f.kind, g.kind) << function;
    EXPECT_NE(f.kind, TimeFunction::Kind::kConstant) << function;
    for (double t : {0.0, 0.05, 0.15, 0.4}) EXPECT_EQ(f.Value(t), g.Value(t)) << function << " at " << t;
  }
  // Errors carry the path of the key.
  std::string text = base;
  text.replace(text.find("FUNCTION"), 8, R"({"type": "table", "t": [0, 0.1, 0.05], "f": [0, 1, 2]})");
  try {
    ReadModelFileText(text);
    ADD_FAILURE() << "an unsorted table was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("loads[0].function.t[2]: t[2] = 0.05 s: must be > t[1]"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ancf
