// Constant and ramp time functions.
#include "engine/model/time_function.hpp"

#include <cmath>
#include <stdexcept>

#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"

namespace ancf {

double TimeFunction::Value(double t) const {
  if (kind == Kind::kConstant) return 1.0;
  if (t <= t0) return 0.0;
  if (t >= t1) return 1.0;
  return (t - t0) / (t1 - t0);
}

double TimeFunction::Rate(double t) const {
  if (kind == Kind::kConstant) return 0.0;
  return (t >= t0 && t < t1) ? 1.0 / (t1 - t0) : 0.0;
}

std::string TimeFunction::Describe() const {
  if (kind == Kind::kConstant) return "constant";
  return "ramp(" + FormatNumber(t0) + "," + FormatNumber(t1) + ")";
}

void Validate(const TimeFunction& f) {
  if (f.kind == TimeFunction::Kind::kConstant) return;
  RequireParameter(std::isfinite(f.t0), "t0", f.t0, "s", "finite (ramp start)");
  RequireParameter(f.t1 > f.t0, "t1", f.t1, "s", "> t0 = " + FormatNumber(f.t0) + " s (ramp end)");
}

}  // namespace ancf
