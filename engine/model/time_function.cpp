// Time functions and their derivatives (see time_function.hpp).
#include "engine/model/time_function.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include <muParser.h>

#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"

namespace ancf {

// The parsed expressions of one expression function, each with its own variable t: muparser
// evaluates through mutable stacks, so an evaluation holds the mutex.
struct TimeFunction::Compiled {
  struct Parsed {
    mu::Parser parser;
    double t = 0.0;
  };
  std::unique_ptr<Parsed> f, df, ddf;  // df, ddf null when not given
  mutable std::mutex mutex;

  static std::unique_ptr<Parsed> Parse(const std::string& text, const char* key) {
    auto p = std::make_unique<Parsed>();
    try {
      p->parser.DefineVar("t", &p->t);
      // muparser's own _pi and _e carry 12 digits; ours carry the double's 16.
      p->parser.DefineConst("_pi", std::numbers::pi);
      p->parser.DefineConst("pi", std::numbers::pi);
      p->parser.DefineConst("_e", std::numbers::e);
      p->parser.SetExpr(text);
      p->parser.Eval();  // muparser checks the whole expression at its first evaluation
    } catch (const mu::Parser::exception_type& e) {
      throw InvalidParameter(key, std::string("expression ") + std::string(key) + " = '" + text + "': " + e.GetMsg());
    }
    return p;
  }

  double Eval(Parsed& p, double t) const {
    std::lock_guard<std::mutex> lock(mutex);
    p.t = t;
    return p.parser.Eval();
  }
};

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Quintic smooth step s(x) on [0, 1] and its first two derivatives.
double Step(double x) { return x * x * x * (10.0 + x * (-15.0 + 6.0 * x)); }
double StepRate(double x) { return 30.0 * x * x * (1.0 - x) * (1.0 - x); }
double StepAcceleration(double x) { return 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x); }

// Table segment i (t_i <= t < t_i+1) with the knot slopes m_i, m_i+1: the slope at a knot is that
// of the parabola through it and its neighbours, one-sided at the ends.
struct Segment {
  double h, f0, f1, m0, m1;
};

double KnotSlope(const std::vector<double>& t, const std::vector<double>& f, std::size_t i) {
  const std::size_t n = t.size();
  if (i == 0) return (f[1] - f[0]) / (t[1] - t[0]);
  if (i == n - 1) return (f[n - 1] - f[n - 2]) / (t[n - 1] - t[n - 2]);
  const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
  const double d0 = (f[i] - f[i - 1]) / h0, d1 = (f[i + 1] - f[i]) / h1;
  return (h1 * d0 + h0 * d1) / (h0 + h1);
}

// The segment that holds t (inside [t_0, t_last)), and the local coordinate x in [0, 1).
Segment Find(const TimeFunction& f, double t, double& x) {
  const auto it = std::upper_bound(f.times.begin(), f.times.end(), t);
  const auto i = static_cast<std::size_t>(
      std::clamp<std::ptrdiff_t>(it - f.times.begin() - 1, 0, static_cast<std::ptrdiff_t>(f.times.size()) - 2));
  const double h = f.times[i + 1] - f.times[i];
  x = (t - f.times[i]) / h;
  return {h, f.values[i], f.values[i + 1], KnotSlope(f.times, f.values, i), KnotSlope(f.times, f.values, i + 1)};
}

// Cubic Hermite on a segment: value, and derivatives with respect to t.
double HermiteValue(const Segment& s, double x) {
  const double x2 = x * x, x3 = x2 * x;
  return (2 * x3 - 3 * x2 + 1) * s.f0 + (x3 - 2 * x2 + x) * s.h * s.m0 + (-2 * x3 + 3 * x2) * s.f1 +
         (x3 - x2) * s.h * s.m1;
}
double HermiteRate(const Segment& s, double x) {
  const double x2 = x * x;
  return ((6 * x2 - 6 * x) * s.f0 + (-6 * x2 + 6 * x) * s.f1) / s.h + (3 * x2 - 4 * x + 1) * s.m0 +
         (3 * x2 - 2 * x) * s.m1;
}
double HermiteAcceleration(const Segment& s, double x) {
  return ((12 * x - 6) * (s.f0 - s.f1) / s.h + (6 * x - 4) * s.m0 + (6 * x - 2) * s.m1) / s.h;
}

// Difference steps of the expression derivatives that are not given.
double RateStep(double t) { return std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(t)); }
double AccelerationStep(double t) {
  return std::sqrt(std::sqrt(std::numeric_limits<double>::epsilon())) * std::max(1.0, std::abs(t));
}

}  // namespace

TimeFunction TimeFunction::Harmonic(double amplitude, double frequency, double phase, double offset) {
  TimeFunction f;
  f.kind = Kind::kHarmonic;
  f.amplitude = amplitude;
  f.frequency = frequency;
  f.phase = phase;
  f.offset = offset;
  return f;
}

TimeFunction TimeFunction::Ramp(double t0, double t1) {
  TimeFunction f;
  f.kind = Kind::kRamp;
  f.t0 = t0;
  f.t1 = t1;
  return f;
}

TimeFunction TimeFunction::SmoothStep(double t0, double t1) {
  TimeFunction f = Ramp(t0, t1);
  f.kind = Kind::kSmoothStep;
  return f;
}

TimeFunction TimeFunction::Table(std::vector<double> times, std::vector<double> values) {
  TimeFunction f;
  f.kind = Kind::kTable;
  f.times = std::move(times);
  f.values = std::move(values);
  return f;
}

TimeFunction TimeFunction::Expression(std::string text, std::string df, std::string ddf) {
  TimeFunction f;
  f.kind = Kind::kExpression;
  f.expression = std::move(text);
  f.rate_expression = std::move(df);
  f.acceleration_expression = std::move(ddf);
  auto compiled = std::make_shared<Compiled>();
  compiled->f = Compiled::Parse(f.expression, "f");
  if (!f.rate_expression.empty()) compiled->df = Compiled::Parse(f.rate_expression, "df");
  if (!f.acceleration_expression.empty()) compiled->ddf = Compiled::Parse(f.acceleration_expression, "ddf");
  f.compiled = std::move(compiled);
  return f;
}

double TimeFunction::Value(double t) const {
  switch (kind) {
    case Kind::kConstant: return 1.0;
    case Kind::kRamp:
      if (t <= t0) return 0.0;
      if (t >= t1) return 1.0;
      return (t - t0) / (t1 - t0);
    case Kind::kHarmonic: return offset + amplitude * std::sin(kTwoPi * frequency * t + phase);
    case Kind::kSmoothStep: return t <= t0 ? 0.0 : t >= t1 ? 1.0 : Step((t - t0) / (t1 - t0));
    case Kind::kTable: {
      if (t <= times.front()) return values.front();
      if (t >= times.back()) return values.back();
      double x = 0.0;
      const Segment s = Find(*this, t, x);
      return HermiteValue(s, x);
    }
    case Kind::kExpression: return compiled->Eval(*compiled->f, t);
  }
  return 0.0;
}

double TimeFunction::Rate(double t) const {
  switch (kind) {
    case Kind::kConstant: return 0.0;
    case Kind::kRamp: return (t >= t0 && t < t1) ? 1.0 / (t1 - t0) : 0.0;
    case Kind::kHarmonic: return amplitude * kTwoPi * frequency * std::cos(kTwoPi * frequency * t + phase);
    case Kind::kSmoothStep: return t <= t0 || t >= t1 ? 0.0 : StepRate((t - t0) / (t1 - t0)) / (t1 - t0);
    case Kind::kTable: {
      if (t < times.front() || t >= times.back()) return 0.0;
      double x = 0.0;
      const Segment s = Find(*this, t, x);
      return HermiteRate(s, x);
    }
    case Kind::kExpression: {
      if (compiled->df) return compiled->Eval(*compiled->df, t);
      const double h = RateStep(t);
      return (compiled->Eval(*compiled->f, t + h) - compiled->Eval(*compiled->f, t - h)) / (2.0 * h);
    }
  }
  return 0.0;
}

double TimeFunction::Acceleration(double t) const {
  switch (kind) {
    case Kind::kConstant:
    case Kind::kRamp: return 0.0;
    case Kind::kHarmonic:
      return -amplitude * kTwoPi * frequency * kTwoPi * frequency * std::sin(kTwoPi * frequency * t + phase);
    case Kind::kSmoothStep:
      return t <= t0 || t >= t1 ? 0.0 : StepAcceleration((t - t0) / (t1 - t0)) / ((t1 - t0) * (t1 - t0));
    case Kind::kTable: {
      if (t < times.front() || t >= times.back()) return 0.0;
      double x = 0.0;
      const Segment s = Find(*this, t, x);
      return HermiteAcceleration(s, x);
    }
    case Kind::kExpression: {
      if (compiled->ddf) return compiled->Eval(*compiled->ddf, t);
      if (compiled->df) {
        const double h = RateStep(t);
        return (compiled->Eval(*compiled->df, t + h) - compiled->Eval(*compiled->df, t - h)) / (2.0 * h);
      }
      const double h = AccelerationStep(t);
      return (compiled->Eval(*compiled->f, t + h) - 2.0 * compiled->Eval(*compiled->f, t) +
              compiled->Eval(*compiled->f, t - h)) /
             (h * h);
    }
  }
  return 0.0;
}

std::string TimeFunction::Describe() const {
  switch (kind) {
    case Kind::kConstant: return "constant";
    case Kind::kRamp: return std::string("ramp(") + FormatNumber(t0) + "," + FormatNumber(t1) + ")";
    case Kind::kHarmonic:
      return std::string("harmonic(") + FormatNumber(amplitude) + "," + FormatNumber(frequency) + " Hz," +
             FormatNumber(phase) + " rad," + FormatNumber(offset) + ")";
    case Kind::kSmoothStep: return std::string("smooth-step(") + FormatNumber(t0) + "," + FormatNumber(t1) + ")";
    case Kind::kTable: return std::string("table(") + std::to_string(times.size()) + " points)";
    case Kind::kExpression: return std::string("expression(") + expression + ")";
  }
  return "?";
}

void Validate(const TimeFunction& f) {
  switch (f.kind) {
    case TimeFunction::Kind::kConstant: return;
    case TimeFunction::Kind::kRamp:
    case TimeFunction::Kind::kSmoothStep:
      RequireParameter(std::isfinite(f.t0), "t0", f.t0, "s", "finite (start)");
      RequireParameter(f.t1 > f.t0, "t1", f.t1, "s", "> t0 = " + FormatNumber(f.t0) + " s (end)");
      return;
    case TimeFunction::Kind::kHarmonic:
      RequireParameter(true, "amplitude", f.amplitude, "", "finite");
      RequireParameter(f.frequency >= 0.0, "frequency", f.frequency, "Hz", ">= 0");
      RequireParameter(true, "phase", f.phase, "rad", "finite");
      RequireParameter(true, "offset", f.offset, "", "finite");
      return;
    case TimeFunction::Kind::kTable: {
      if (f.times.size() < 2 || f.times.size() != f.values.size()) {
        throw InvalidParameter("t", std::string("table t has ") + std::to_string(f.times.size()) + " times and f " +
                                        std::to_string(f.values.size()) + " values: must be as many, at least 2");
      }
      for (std::size_t i = 0; i < f.times.size(); ++i) {
        const std::string at = std::string("[") + std::to_string(i) + "]";
        RequireParameter(i == 0 || f.times[i] > f.times[i - 1], "t" + at, f.times[i], "s",
                         i == 0 ? std::string("finite")
                                : std::string("> t[") + std::to_string(i - 1) + "] (times strictly increasing)");
        RequireParameter(true, "f" + at, f.values[i], "", "finite");
      }
      return;
    }
    case TimeFunction::Kind::kExpression:
      if (!f.compiled)
        throw InvalidParameter("f", std::string("expression f = '") + f.expression + "': not parsed (use Expression)");
      return;
  }
}

}  // namespace ancf
