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
  RequireParameter(s.output_dt > 0.0 && s.output_dt <= s.t_end - s.t0, "output_dt", s.output_dt, "s",
                   "> 0 and <= t_end - t0 = " + FormatNumber(s.t_end - s.t0) + " s");
  // The output times (each one a sample the writers receive), bounded before the run begins.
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

OutputTimes::OutputTimes(const DynamicSettings& s) : t0_(s.t0), t_end_(s.t_end), dt_(s.output_dt) {
  // k = 1 .. k_last with t0 + k dt < t_end - 1e-6 dt, then t_end: k_last estimated, then moved
  // onto the exact test (Validate bounds the count, so the estimate fits a long).
  const double limit = s.t_end - 1e-6 * s.output_dt;
  const auto below = [&](long k) { return s.t0 + static_cast<double>(k) * s.output_dt < limit; };
  long k = std::max(0L, static_cast<long>(std::ceil((limit - s.t0) / s.output_dt)) - 1);
  while (k > 0 && !below(k)) --k;
  while (below(k + 1)) ++k;
  count_ = k + 1;
}

void RequireResumable(const RunState& r, const DynamicSettings& s, int n, int m) {
  const bool fits = r.q.size() == n && r.v.size() == n && r.lambda.size() == m && r.qdd.size() == n &&
                    r.a.size() == n && r.q.allFinite() && r.v.allFinite() && r.lambda.allFinite() &&
                    r.qdd.allFinite() && r.a.allFinite();
  if (!fits) {
    throw std::invalid_argument("resume: the state has " + std::to_string(r.q.size()) + " coordinates and " +
                                std::to_string(r.lambda.size()) + " multipliers, expected " + std::to_string(n) +
                                " and " + std::to_string(m) + " finite ones (a checkpoint of another model?)");
  }
  const bool in_run = r.t >= s.t0 && r.t <= s.t_end && r.next_output >= 0 && r.next_output <= OutputTimes(s).size() &&
                      r.sample_count >= 1 && r.h_run >= 0.0 && std::isfinite(r.h_run) && r.successes >= 0 &&
                      r.stats.steps >= 0;
  if (!in_run) {
    throw std::invalid_argument("resume: the state at t = " + FormatNumber(r.t) + " s (output " +
                                std::to_string(r.next_output) + ", " + std::to_string(r.sample_count) +
                                " samples) is not one of a run over [" + FormatNumber(s.t0) + ", " +
                                FormatNumber(s.t_end) + "] s");
  }
}

void Trajectory::Add(Sample s, bool keep_all, const std::function<void(const Sample&)>& on_sample) {
  if (!keep_all) samples.clear();
  samples.push_back(std::move(s));
  ++sample_count;
  if (on_sample) on_sample(samples.back());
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
