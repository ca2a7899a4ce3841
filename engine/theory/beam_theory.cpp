// Beam-theory references by composite Gauss quadrature and RK4 (see beam_theory.hpp).
#include "engine/theory/beam_theory.hpp"

#include <cmath>
#include <functional>
#include <numbers>
#include <utility>

#include "engine/element/quadrature.hpp"

namespace ancf {
namespace {

// Composite rule: kIntervals subintervals with 4 Gauss points each; the integrands are smooth
// rational functions, so the relative error is far below 1e-12.
constexpr int kIntervals = 400;
// RK4 steps of the elastica: error O(h^4) ~ 1e-15 relative.
constexpr int kElasticaSteps = 20000;

double Integrate(double L, const std::function<double(double)>& f) {
  static const GaussRule1D rule = GaussLegendre(4);
  const double h = L / kIntervals;
  double sum = 0.0;
  for (int i = 0; i < kIntervals; ++i) {
    for (std::size_t k = 0; k < rule.points.size(); ++k) {
      sum += 0.5 * h * rule.weights[k] * f((i + 0.5 * (rule.points[k] + 1.0)) * h);
    }
  }
  return sum;
}

}  // namespace

double CowperShearFactor(double nu) { return 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu); }

double SaintVenantTorsionConstant(double a, double b) {
  if (a < b) std::swap(a, b);
  // J = a b^3 / 3 [1 - (192 / pi^5) (b / a) sum_{n odd} tanh(n pi a / (2 b)) / n^5].
  double sum = 0.0;
  for (int n = 1; n < 200; n += 2) sum += std::tanh(n * std::numbers::pi * a / (2.0 * b)) / std::pow(n, 5);
  return a * b * b * b / 3.0 * (1.0 - 192.0 / std::pow(std::numbers::pi, 5) * (b / a) * sum);
}

CantileverResponse LinearCantilever(const CantileverInput& in, const Vec3& F, const Vec3& M, bool with_shear) {
  const double L = in.length, E = in.material.E, G = in.material.mu();
  const double k = CowperShearFactor(in.material.nu);
  const Section& s = in.section;
  auto a = [&](double x) { return s.a(x / L); };
  auto b = [&](double x) { return s.b(x / L); };
  auto Iz = [&](double x) { return b(x) * std::pow(a(x), 3) / 12.0; };
  auto Iy = [&](double x) { return a(x) * std::pow(b(x), 3) / 12.0; };
  auto A = [&](double x) { return a(x) * b(x); };
  auto Mz = [&](double x) { return M.z() + F.y() * (L - x); };
  auto My = [&](double x) { return M.y() - F.z() * (L - x); };
  CantileverResponse r;
  r.tip_displacement.x() = Integrate(L, [&](double x) { return F.x() / (E * A(x)); });
  r.tip_displacement.y() = Integrate(L, [&](double x) { return (L - x) * Mz(x) / (E * Iz(x)); });
  r.tip_displacement.z() = Integrate(L, [&](double x) { return -(L - x) * My(x) / (E * Iy(x)); });
  if (with_shear) {
    r.tip_displacement.y() += Integrate(L, [&](double x) { return F.y() / (k * G * A(x)); });
    r.tip_displacement.z() += Integrate(L, [&](double x) { return F.z() / (k * G * A(x)); });
  }
  r.tip_rotation.x() = Integrate(L, [&](double x) { return M.x() / (G * SaintVenantTorsionConstant(a(x), b(x))); });
  r.tip_rotation.y() = Integrate(L, [&](double x) { return My(x) / (E * Iy(x)); });
  r.tip_rotation.z() = Integrate(L, [&](double x) { return Mz(x) / (E * Iz(x)); });
  return r;
}

CantileverResponse ElasticaEndMoment(const CantileverInput& in, double Mz) {
  const double L = in.length, E = in.material.E;
  const Section& s = in.section;
  auto kappa = [&](double x) { return Mz / (E * s.b(x / L) * std::pow(s.a(x / L), 3) / 12.0); };
  // State (theta, x, y) along the arc length: theta' = kappa, x' = cos theta, y' = sin theta.
  double theta = 0.0, x = 0.0, y = 0.0;
  const double h = L / kElasticaSteps;
  for (int i = 0; i < kElasticaSteps; ++i) {
    const double s0 = i * h;
    const double k1 = kappa(s0), k2 = kappa(s0 + 0.5 * h), k4 = kappa(s0 + h);
    const double t1 = theta, t2 = theta + 0.5 * h * k1, t3 = theta + 0.5 * h * k2, t4 = theta + h * k2;
    x += h / 6.0 * (std::cos(t1) + 2 * std::cos(t2) + 2 * std::cos(t3) + std::cos(t4));
    y += h / 6.0 * (std::sin(t1) + 2 * std::sin(t2) + 2 * std::sin(t3) + std::sin(t4));
    theta += h / 6.0 * (k1 + 4 * k2 + k4);
  }
  CantileverResponse r;
  r.tip_displacement = Vec3(x - L, y, 0.0);
  r.tip_rotation = Vec3(0.0, 0.0, theta);
  return r;
}

}  // namespace ancf
