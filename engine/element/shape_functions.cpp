// Shape functions of both taper models and the published model-II slope derivatives.
#include "engine/element/shape_functions.hpp"

#include <stdexcept>

namespace ancf {

ShapeAt EvalShape(Taper taper, double l, const Section& sec, double xi, double eta, double zeta) {
  ShapeAt out;
  const double xi2 = xi * xi, xi3 = xi2 * xi;
  // Cubic Hermite functions of the axis (s1, s2, s5, s6) depend on xi only.
  out.s(0) = 1.0 - 3.0 * xi2 + 2.0 * xi3;
  out.s(1) = l * (xi - 2.0 * xi2 + xi3);
  out.s(4) = 3.0 * xi2 - 2.0 * xi3;
  out.s(5) = l * (-xi2 + xi3);
  out.ds.setZero();
  out.ds(0, 0) = -6.0 * xi + 6.0 * xi2;
  out.ds(1, 0) = l * (1.0 - 4.0 * xi + 3.0 * xi2);
  out.ds(4, 0) = 6.0 * xi - 6.0 * xi2;
  out.ds(5, 0) = l * (-2.0 * xi + 3.0 * xi2);
  // Section functions: model I uses the local sides a(xi), b(xi) (eq. 2-4), model II the
  // nodal sides a0, a1, b0, b1 (eq. 5).
  if (taper == Taper::kI) {
    const double a = sec.a(xi), b = sec.b(xi);
    const double da = sec.a1 - sec.a0, db = sec.b1 - sec.b0;
    out.s(2) = (1.0 - xi) * a * eta;
    out.s(3) = (1.0 - xi) * b * zeta;
    out.s(6) = xi * a * eta;
    out.s(7) = xi * b * zeta;
    out.ds(2, 0) = (-a + (1.0 - xi) * da) * eta;
    out.ds(2, 1) = (1.0 - xi) * a;
    out.ds(3, 0) = (-b + (1.0 - xi) * db) * zeta;
    out.ds(3, 2) = (1.0 - xi) * b;
    out.ds(6, 0) = (a + xi * da) * eta;
    out.ds(6, 1) = xi * a;
    out.ds(7, 0) = (b + xi * db) * zeta;
    out.ds(7, 2) = xi * b;
  } else {
    out.s(2) = sec.a0 * (1.0 - xi) * eta;
    out.s(3) = sec.b0 * (1.0 - xi) * zeta;
    out.s(6) = sec.a1 * xi * eta;
    out.s(7) = sec.b1 * xi * zeta;
    out.ds(2, 0) = -sec.a0 * eta;
    out.ds(2, 1) = sec.a0 * (1.0 - xi);
    out.ds(3, 0) = -sec.b0 * zeta;
    out.ds(3, 2) = sec.b0 * (1.0 - xi);
    out.ds(6, 0) = sec.a1 * eta;
    out.ds(6, 1) = sec.a1 * xi;
    out.ds(7, 0) = sec.b1 * zeta;
    out.ds(7, 2) = sec.b1 * xi;
  }
  return out;
}

Mat83 PublishedModelIIGradients(double l, const Section& sec, double xi, double eta, double zeta) {
  const ShapeAt shape = EvalShape(Taper::kII, l, sec, xi, eta, zeta);
  Mat83 d = Mat83::Zero();
  // d/dx = (1/l) d/dxi at fixed (eta, zeta): the taper term of d(eta)/dx is dropped.
  d.col(0) = shape.ds.col(0) / l;
  // Transverse slopes as in model I.
  d(2, 1) = 1.0 - xi;
  d(6, 1) = xi;
  d(3, 2) = 1.0 - xi;
  d(7, 2) = xi;
  return d;
}

}  // namespace ancf
