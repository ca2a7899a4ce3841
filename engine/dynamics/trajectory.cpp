// Samples, output times and validation of dynamic settings.
#include "engine/dynamics/trajectory.hpp"
#include "engine/base/errors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/base/format.hpp"

namespace ancf {

void Validate(const DynamicSettings& s, int num_q) {
  RequireParameter(true, "t0", s.t0, "s", "finite");
  RequireParameter(s.t_end > s.t0, "t_end", s.t_end, "s", "finite and > t0 = " + FormatNumber(s.t0) + " s");
  RequireParameter(s.output_dt > 0.0, "output_dt", s.output_dt, "s", "> 0");
  // The output times are held (and sampled) one by one: bounded, before anything is allocated.
  const double outputs = std::ceil((s.t_end - s.t0) / s.output_dt);
  if (!(outputs <= static_cast<double>(kMaxOutputTimes))) {
    throw InvalidParameter("output_dt", "output_dt = " + FormatNumber(s.output_dt) + " s: gives " +
                                            FormatNumber(outputs) + " output times over [" + FormatNumber(s.t0) + ", " +
                                            FormatNumber(s.t_end) + "] s, more than the limit " +
                                            std::to_string(kMaxOutputTimes));
  }
  RequireResolvable(s, s.output_dt, "output_dt");
  if (s.q0.size() != 0 && ((num_q >= 0 && s.q0.size() != num_q) || !s.q0.allFinite())) {
    throw std::invalid_argument("initial coordinates: " + std::to_string(s.q0.size()) + " values, expected " +
                                std::to_string(num_q) + " finite ones");
  }
  if (s.v0.size() != 0 && ((num_q >= 0 && s.v0.size() != num_q) || !s.v0.allFinite())) {
    throw std::invalid_argument("initial velocities: " + std::to_string(s.v0.size()) + " values, expected " +
                                std::to_string(num_q) + " finite ones");
  }
  RequireParameter(s.max_seconds > 0.0, "max_seconds", s.max_seconds, "s", "> 0", true);
  RequireCount(s.max_steps >= 1, "max_steps", s.max_steps, ">= 1");
}

void RequireResolvable(const DynamicSettings& s, double dt, const std::string& key) {
  const double t = std::max(std::abs(s.t0), std::abs(s.t_end));
  const double resolution = kTimeResolutionUlps * (std::nextafter(t, INFINITY) - t);
  if (!(dt >= resolution)) {
    throw InvalidParameter(
        key, key + " = " + FormatNumber(dt) + " s: below the time resolution at t = " + FormatNumber(t) + " s (" +
                 FormatNumber(resolution) + " s, " + std::to_string(static_cast<long>(kTimeResolutionUlps)) +
                 " units in the last place of t): t + dt would not advance t accurately");
  }
}

std::vector<double> OutputTimes(const DynamicSettings& s) {
  std::vector<double> times;
  // Times are computed as t0 + k dt (no accumulated round-off); one closer than dt / 1e6 to
  // t_end is merged with it.
  for (long k = 1;; ++k) {
    const double t = s.t0 + k * s.output_dt;
    if (t >= s.t_end - 1e-6 * s.output_dt) break;
    times.push_back(t);
  }
  times.push_back(s.t_end);
  return times;
}

Sample MakeSample(const Assembly& assembly, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                  const Eigen::VectorXd& lambda) {
  Sample s;
  s.t = t;
  s.q = q;
  s.v = v;
  s.lambda = lambda;
  const Instant at{t, 1.0};
  s.kinetic = assembly.KineticEnergy(v);
  s.potential = assembly.GravityPotential(at, q);
  s.elastic = assembly.StrainEnergy(q);
  s.total = s.kinetic + s.potential + s.elastic;
  const int m = assembly.num_lambda();
  if (m > 0) {
    Eigen::VectorXd phi(m), phi_t(m);
    std::vector<double> g(static_cast<std::size_t>(assembly.g_pattern().nnz()));
    assembly.CalcPhi(at, q, phi);
    assembly.CalcPhiT(at, q, phi_t);
    assembly.CalcConstraintJacobian(at, q, g);
    s.phi_max = phi.cwiseAbs().maxCoeff();
    s.phi_dot_max = (View(assembly.g_pattern(), g) * v + phi_t).cwiseAbs().maxCoeff();
  }
  return s;
}

}  // namespace ancf
