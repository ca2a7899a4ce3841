// Scalar time functions that multiply loads and prescribed motions: constant 1, or a linear
// ramp from 0 at t0 to 1 at t1 (constant 1 afterwards). Value, first and second derivative.
#pragma once

#include <string>
#include <string_view>

namespace ancf {

struct TimeFunction {
  enum class Kind { kConstant, kRamp };
  Kind kind = Kind::kConstant;
  double t0 = 0.0;  // ramp start [s]
  double t1 = 1.0;  // ramp end [s], > t0

  static TimeFunction Constant() { return {}; }
  static TimeFunction Ramp(double t0, double t1) { return {Kind::kRamp, t0, t1}; }

  // f(t) [-].
  double Value(double t) const;
  // f'(t) [1/s] (right derivative at the kinks).
  double Rate(double t) const;
  // f''(t) [1/s^2] (zero: piecewise linear).
  double Acceleration(double) const { return 0.0; }
  // "constant" or "ramp(t0,t1)".
  std::string Describe() const;
};

// Throw std::invalid_argument unless t0, t1 are finite and t1 > t0 for a ramp.
void Validate(const TimeFunction& f);

}  // namespace ancf
