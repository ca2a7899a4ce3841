// Scalar time functions that multiply loads and prescribed motions, with their first and second
// derivatives (docs/theory.md §4.6):
//   constant     f = 1
//   ramp         linear from 0 at t0 to 1 at t1, constant outside (a piecewise linear function:
//                f'' = 0, f' the right derivative at the kinks)
//   harmonic     f = offset + A sin(2 pi nu t + phase)
//   smooth-step  0 before t0, 1 after t1, the quintic 10 s^3 - 15 s^4 + 6 s^5 of s = (t - t0) /
//                (t1 - t0) between: f' and f'' vanish at both ends
//   table        piecewise cubic Hermite through (t_i, f_i), C1: the slope at a knot is that of
//                the parabola through it and its neighbours (one-sided at the ends); held at the
//                end values outside [t_0, t_last] (f' = f'' = 0 there)
//   expression   f(t) written in muparser's syntax (variable t [s]), with optional expressions of
//                f' and f''; a missing derivative is a central difference of the one below it,
//                step eps^(1/3) max(1, |t|) for f' and eps^(1/4) max(1, |t|) for f''
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ancf {

struct TimeFunction {
  enum class Kind { kConstant, kRamp, kHarmonic, kSmoothStep, kTable, kExpression };
  Kind kind = Kind::kConstant;
  double t0 = 0.0;  // ramp and smooth-step start [s]
  double t1 = 1.0;  // ramp and smooth-step end [s], > t0
  // Harmonic: amplitude A [-], frequency nu [Hz], phase [rad], offset [-].
  double amplitude = 1.0;
  double frequency = 0.0;
  double phase = 0.0;
  double offset = 0.0;
  // Table: times [s], strictly increasing, at least two, and values [-].
  std::vector<double> times;
  std::vector<double> values;
  // Expression: f(t), and f'(t), f''(t) when given (empty: by differences).
  std::string expression;
  std::string rate_expression;
  std::string acceleration_expression;
  struct Compiled;                           // the parsed expressions (time_function.cpp)
  std::shared_ptr<const Compiled> compiled;  // shared by copies; evaluation is thread-safe

  static TimeFunction Constant() { return {}; }
  static TimeFunction Ramp(double t0, double t1);
  static TimeFunction Harmonic(double amplitude, double frequency, double phase, double offset);
  static TimeFunction SmoothStep(double t0, double t1);
  static TimeFunction Table(std::vector<double> times, std::vector<double> values);
  // Parses the expressions; throws InvalidParameter ("f", "df" or "ddf") naming a syntax error.
  static TimeFunction Expression(std::string f, std::string df = {}, std::string ddf = {});

  // f(t) [-].
  double Value(double t) const;
  // f'(t) [1/s].
  double Rate(double t) const;
  // f''(t) [1/s^2].
  double Acceleration(double t) const;
  // "constant", "ramp(t0,t1)", "harmonic(A,nu Hz,phase,offset)", ...
  std::string Describe() const;
};

// Throws InvalidParameter (keys t0, t1, amplitude, frequency, phase, offset, t, f) unless the
// parameters of f's kind are finite and consistent (t1 > t0, frequency >= 0, a table of at least
// two points with strictly increasing times).
void Validate(const TimeFunction& f);

}  // namespace ancf
