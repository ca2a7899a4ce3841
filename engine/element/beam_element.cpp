// Precomputation and kernels of the tapered ANCF beam element (see beam_element.hpp).
#include "engine/element/beam_element.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

#include "engine/io/format.hpp"

namespace ancf {
namespace {

// Mass and gravity use the element's rule, at least 4 x 2 x 2 points, as the paper does: exact
// on uniform sections (integrands of degree <= 6 in xi, <= 2 in eta and zeta); on a tapered
// section the degree-8 terms of s_i s_j a(xi) b(xi) are integrated approximately. The paper's
// Table 1 (one element, second bending mode) is reproduced only with this rule: an exact
// 5-point mass shifts that frequency by 1 %.
Quadrature MassQuadrature(const Quadrature& q) { return {std::max(q.nx, 4), std::max(q.ny, 2), std::max(q.nz, 2)}; }

// Green-Lagrange strain E = (C - C0) / 2 and S = lambda tr(E) I + 2 mu E.
Mat3 StVenantKirchhoff(const Mat3& E, double lambda, double mu) {
  return lambda * E.trace() * Mat3::Identity() + 2.0 * mu * E;
}

// Voigt order [E11, E22, E33, 2 E23, 2 E13, 2 E12] (engineering shears) and its inverse for a
// stress [S11, S22, S33, S23, S13, S12].
Vec6 ToVoigt(const Mat3& E) {
  Vec6 v;
  v << E(0, 0), E(1, 1), E(2, 2), 2.0 * E(1, 2), 2.0 * E(0, 2), 2.0 * E(0, 1);
  return v;
}
Mat3 StressFromVoigt(const Vec6& s) {
  Mat3 S;
  S << s(0), s(5), s(4), s(5), s(1), s(3), s(4), s(3), s(2);
  return S;
}

// Axis pairs (i <= j) of the axis-major continuum tangent.
constexpr int kPairI[6] = {0, 0, 0, 1, 1, 2};
constexpr int kPairJ[6] = {0, 1, 2, 1, 2, 2};

// Voigt pairs (A, B) of the six rows.
constexpr int kVoigtA[6] = {0, 1, 2, 1, 0, 0};
constexpr int kVoigtB[6] = {0, 1, 2, 2, 2, 1};

// B = dE_v/de (6 x 24) for the deformation gradient F and the gradients D (row k = D_k):
// dE_AA/de_ki = F_iA D_kA, d(2 E_AB)/de_ki = F_iA D_kB + F_iB D_kA.
Eigen::Matrix<double, 6, 24> StrainDerivative(const Mat3& F, const Mat83& D) {
  Eigen::Matrix<double, 6, 24> B;
  for (int r = 0; r < 6; ++r) {
    const int a = kVoigtA[r], b = kVoigtB[r];
    for (int k = 0; k < kShapeFunctions; ++k) {
      const Vec3 col = (a == b) ? Vec3(F.col(a) * D(k, a)) : Vec3(F.col(a) * D(k, b) + F.col(b) * D(k, a));
      B.block<1, 3>(r, 3 * k) = col.transpose();
    }
  }
  return B;
}

}  // namespace

BeamElement::BeamElement(const Vec24& e0, const Section& section, const Material& material,
                         Taper taper, const Quadrature& quadrature, Formulation formulation)
    : e0_(e0), section_(section), material_(material), taper_(taper), quadrature_(quadrature),
      formulation_(formulation) {
  Validate(section_);
  Validate(material_);
  Validate(quadrature_);
  if (!e0_.allFinite()) throw std::invalid_argument("element reference coordinates: must be finite");
  length_ = (e0_.segment<3>(12) - e0_.segment<3>(0)).norm();
  if (!(length_ > 0.0)) {
    throw std::invalid_argument("element length = 0 m: the two nodes coincide; must be > 0");
  }

  // Stiffness rule: Gauss-Legendre points mapped to xi in [0,1], eta, zeta in [-1/2, 1/2].
  const GaussRule1D gx = GaussLegendre(quadrature_.nx);
  const GaussRule1D gy = GaussLegendre(quadrature_.ny);
  const GaussRule1D gz = GaussLegendre(quadrature_.nz);
  points_.reserve(static_cast<std::size_t>(quadrature_.nx * quadrature_.ny * quadrature_.nz));
  for (int i = 0; i < quadrature_.nx; ++i) {
    for (int j = 0; j < quadrature_.ny; ++j) {
      for (int k = 0; k < quadrature_.nz; ++k) {
        const double xi = 0.5 * (gx.points[i] + 1.0);
        const double eta = 0.5 * gy.points[j];
        const double zeta = 0.5 * gz.points[k];
        const PointGeometry geo = Geometry(xi, eta, zeta);
        points_.push_back({geo.D, geo.C0, 0.125 * gx.weights[i] * gy.weights[j] * gz.weights[k] * geo.det_j0});
      }
    }
  }

  // The isotropic law in Voigt form, for the damped continuum.
  {
    const double lambda = material_.lambda(), mu = material_.mu();
    d_iso_.setZero();
    d_iso_.topLeftCorner<3, 3>().setConstant(lambda);
    d_iso_.topLeftCorner<3, 3>().diagonal().array() += 2.0 * mu;
    d_iso_.bottomRightCorner<3, 3>().diagonal().setConstant(mu);
  }

  // Enhanced formulation: D0 on the full rule, Dv on the beam axis (weight = section area x l).
  if (formulation_ == Formulation::kEnhanced) {
    const double E = material_.E, lambda = material_.lambda(), mu = material_.mu();
    const double k = 10.0 * (1.0 + material_.nu) / (12.0 + 11.0 * material_.nu);
    d_full_.diagonal() << E, E, E, mu, k * mu, k * mu;
    d_axis_.topLeftCorner<3, 3>().setConstant(lambda);
    d_axis_.topLeftCorner<3, 3>().diagonal().array() += 2.0 * mu - E;
    for (int i = 0; i < quadrature_.nx; ++i) {
      const PointGeometry geo = Geometry(0.5 * (gx.points[i] + 1.0), 0.0, 0.0);
      axis_points_.push_back({geo.D, geo.C0, 0.5 * gx.weights[i] * geo.det_j0});
    }
  }

  // Mass block and gravity shape vector: int rho s s^T dV and int rho s dV.
  const Quadrature mq = MassQuadrature(quadrature_);
  const GaussRule1D mx = GaussLegendre(mq.nx);
  const GaussRule1D my = GaussLegendre(mq.ny);
  const GaussRule1D mz = GaussLegendre(mq.nz);
  mass_block_.setZero();
  gravity_shape_.setZero();
  total_mass_ = 0.0;
  for (int i = 0; i < mq.nx; ++i) {
    for (int j = 0; j < mq.ny; ++j) {
      for (int k = 0; k < mq.nz; ++k) {
        const double xi = 0.5 * (mx.points[i] + 1.0);
        const double eta = 0.5 * my.points[j];
        const double zeta = 0.5 * mz.points[k];
        const ShapeAt shape = EvalShape(taper_, length_, section_, xi, eta, zeta);
        const Mat3 j0 = AsNodalVectors(e0_) * shape.ds;
        const double w = material_.rho * 0.125 * mx.weights[i] * my.weights[j] * mz.weights[k] * j0.determinant();
        mass_block_.noalias() += w * shape.s * shape.s.transpose();
        gravity_shape_ += w * shape.s;
        total_mass_ += w;
      }
    }
  }
}

BeamElement::PointGeometry BeamElement::Geometry(double xi, double eta, double zeta) const {
  const ShapeAt shape = EvalShape(taper_, length_, section_, xi, eta, zeta);
  // J0 = dX/d(xi, eta, zeta) of the reference body X = S e0.
  const Mat3 j0 = AsNodalVectors(e0_) * shape.ds;
  PointGeometry geo;
  geo.det_j0 = j0.determinant();
  if (!(geo.det_j0 > 0.0)) {
    throw std::invalid_argument("element reference: det J0 = " + FormatNumber(geo.det_j0) + " m^3 at xi = " +
                                FormatNumber(xi) + ": the reference element is degenerate or inverted; must be > 0");
  }
  // D_k: exact gradients with respect to X (I, II-consistent), or the published model-II
  // slope derivatives in the element frame (II).
  if (taper_ == Taper::kII) {
    geo.D = PublishedModelIIGradients(length_, section_, xi, eta, zeta);
  } else {
    geo.D = shape.ds * j0.inverse();
  }
  const Mat3 f0 = AsNodalVectors(e0_) * geo.D;
  geo.C0 = f0.transpose() * f0;
  return geo;
}

void BeamElement::CalcMass(Mat24& M) const {
  M.setZero();
  for (int k = 0; k < kShapeFunctions; ++k) {
    for (int l = 0; l < kShapeFunctions; ++l) {
      M.block<3, 3>(3 * k, 3 * l).diagonal().setConstant(mass_block_(k, l));
    }
  }
}

void BeamElement::CalcGravityForce(const Vec3& g, Vec24& Q) const {
  for (int k = 0; k < kShapeFunctions; ++k) Q.segment<3>(3 * k) = gravity_shape_(k) * g;
}

double BeamElement::StrainEnergy(const Vec24& e) const {
  if (formulation_ == Formulation::kEnhanced) {
    return EvaluateVoigt(points_, d_full_, e, nullptr, 0.0, 0.0, nullptr, nullptr) +
           EvaluateVoigt(axis_points_, d_axis_, e, nullptr, 0.0, 0.0, nullptr, nullptr);
  }
  const double lambda = material_.lambda(), mu = material_.mu();
  double U = 0.0;
  for (const GaussPoint& gp : points_) {
    const Mat3 F = AsNodalVectors(e) * gp.D;
    const Mat3 E = 0.5 * (F.transpose() * F - gp.C0);
    const Mat3 S = StVenantKirchhoff(E, lambda, mu);
    U += 0.5 * gp.w * (S.cwiseProduct(E)).sum();
  }
  return U;
}

void BeamElement::CalcInternalForce(const Vec24& e, Vec24& f) const {
  f.setZero();
  Evaluate(e, nullptr, 0.0, 0.0, &f, nullptr);
}

void BeamElement::CalcStiffness(const Vec24& e, Mat24& K) const {
  K.setZero();
  Evaluate(e, nullptr, 1.0, 0.0, nullptr, &K);
}

void BeamElement::CalcForce(const Vec24& e, const Vec24& v, Vec24& f) const {
  f.setZero();
  Evaluate(e, material_.damping > 0.0 ? &v : nullptr, 0.0, 0.0, &f, nullptr);
}

void BeamElement::AddTangent(const Vec24& e, const Vec24& v, double wK, double wC, Mat24& H) const {
  Evaluate(e, material_.damping > 0.0 ? &v : nullptr, wK, wC, nullptr, &H);
}

double BeamElement::MinDetF(const Vec24& e) const {
  double min_det = std::numeric_limits<double>::infinity();
  for (const GaussPoint& gp : points_) {
    const Mat3 F = AsNodalVectors(e) * gp.D;
    min_det = std::min(min_det, F.determinant());
  }
  return min_det;
}

void BeamElement::Evaluate(const Vec24& e, const Vec24* v, double wK, double wC, Vec24* f,
                           Mat24* H) const {
  if (formulation_ == Formulation::kEnhanced) {
    EvaluateVoigt(points_, d_full_, e, v, wK, wC, f, H);
    EvaluateVoigt(axis_points_, d_axis_, e, v, wK, wC, f, H);
    return;
  }
  // Continuum with Kelvin-Voigt damping: the general Voigt path with the isotropic law.
  if (v && material_.damping > 0.0) {
    EvaluateVoigt(points_, d_iso_, e, v, wK, wC, f, H);
    return;
  }
  // Elastic continuum: per Gauss point F = X D_g (fixed-size 3 x 8 by 8 x 3), the force
  // f = sum_g w F S D_g^T.
  const double lambda = material_.lambda(), mu = material_.mu();
  const int ng = static_cast<int>(points_.size());
  const Eigen::Map<const Mat38> nodal = AsNodalVectors(e);
  Mat38 force = Mat38::Zero();
  // Tangent accumulators in axis-major form (DESIGN §3.3 / issue #8): for axes (i, j) the 8 x 8
  // block over shape functions (k, l) is
  //   lambda B_ij + mu B_ij^T + sum_g w mu (F F^T)_ij D_g D_g^T + delta_ij sum_g w D_g S D_g^T,
  // with B_ij = sum_g w g_i^T g_j and g = F D_g^T (3 x 8), g_i its row i.
  PointsBy8 G[3], Gw[3];
  Mat8 A[6], Gs;
  if (H) {
    for (int i = 0; i < 3; ++i) {
      G[i].resize(ng, 8);
      Gw[i].resize(ng, 8);
    }
    for (Mat8& a : A) a.setZero();
    Gs.setZero();
  }
  for (int g = 0; g < ng; ++g) {
    const GaussPoint& gp = points_[static_cast<std::size_t>(g)];
    const Mat3 F = nodal * gp.D;
    const Mat3 S = StVenantKirchhoff(0.5 * (F.transpose() * F - gp.C0), lambda, mu);
    if (f) force.noalias() += ((gp.w * F) * S) * gp.D.transpose();
    if (!H) continue;
    const Mat83& Dg = gp.D;
    const Mat38 gm = F * Dg.transpose();
    for (int i = 0; i < 3; ++i) {
      G[i].row(g) = gm.row(i);
      Gw[i].row(g) = gp.w * gm.row(i);
    }
    const Mat8 DD = Dg * Dg.transpose();
    const Mat3 FFt = F * F.transpose();
    for (int p = 0; p < 6; ++p) A[p].noalias() += (gp.w * mu * FFt(kPairI[p], kPairJ[p])) * DD;
    Gs.noalias() += Dg * (gp.w * S) * Dg.transpose();
  }
  if (f) *f += Eigen::Map<const Vec24>(force.data());
  if (!H) return;
  // Scatter the six axis pairs into the node-major 24 x 24 tangent (symmetric).
  for (int p = 0; p < 6; ++p) {
    const int i = kPairI[p], j = kPairJ[p];
    const Mat8 B = G[i].transpose() * Gw[j];
    Mat8 K = lambda * B + mu * B.transpose() + A[p];
    if (i == j) K += Gs;
    K *= wK;
    for (int l = 0; l < kShapeFunctions; ++l) {
      for (int k = 0; k < kShapeFunctions; ++k) {
        (*H)(3 * k + i, 3 * l + j) += K(k, l);
        if (i != j) (*H)(3 * l + j, 3 * k + i) += K(k, l);
      }
    }
  }
}

double BeamElement::EvaluateVoigt(const std::vector<GaussPoint>& points, const Mat6& Dv, const Vec24& e,
                                  const Vec24* v, double wK, double wC, Vec24* f, Mat24* H) const {
  const double alpha = v ? material_.damping : 0.0;
  const Eigen::Map<const Mat38> nodal = AsNodalVectors(e);
  Mat38 force = Mat38::Zero();
  double U = 0.0;
  for (const GaussPoint& gp : points) {
    // Strain in Voigt form, stress S_v = D E_v (+ alpha D dE_v/dt).
    const Mat3 F = nodal * gp.D;
    const Vec6 Ev = ToVoigt(0.5 * (F.transpose() * F - gp.C0));
    Vec6 Sv = Dv * Ev;
    U += 0.5 * gp.w * Ev.dot(Sv);
    Mat3 Fdot = Mat3::Zero();
    if (alpha > 0.0) {
      Fdot.noalias() = Eigen::Map<const Mat38>(v->data()) * gp.D;
      const Mat3 FtFdot = F.transpose() * Fdot;
      Sv += alpha * (Dv * ToVoigt(0.5 * (FtFdot + FtFdot.transpose())));
    }
    const Mat3 S = StressFromVoigt(Sv);
    // Force f = int F S D^T dV (= int B^T S_v dV).
    if (f) force.noalias() += gp.w * (F * S) * gp.D.transpose();
    if (!H) continue;
    // Tangent: geometric (D S D^T) (x) I, material (wK + wC alpha) B^T D B, damping wK alpha B^T D B(Fdot).
    const Eigen::Matrix<double, 6, 24> B = StrainDerivative(F, gp.D);
    const Eigen::Matrix<double, 6, 24> DB = Dv * B;
    H->noalias() += (gp.w * (wK + wC * alpha)) * B.transpose() * DB;
    if (alpha > 0.0 && wK != 0.0) {
      H->noalias() += (gp.w * wK * alpha) * DB.transpose() * StrainDerivative(Fdot, gp.D);
    }
    const Mat8 DSD = gp.D * S * gp.D.transpose();
    for (int l = 0; l < kShapeFunctions; ++l) {
      for (int k = 0; k < kShapeFunctions; ++k) H->block<3, 3>(3 * k, 3 * l).diagonal().array() += gp.w * wK * DSD(k, l);
    }
  }
  if (f) *f += Eigen::Map<const Vec24>(force.data());
  return U;
}

StrainStress BeamElement::CalcStrainStress(const Vec24& e, double xi, double eta, double zeta) const {
  const PointGeometry geo = Geometry(xi, eta, zeta);
  const Mat3 F = AsNodalVectors(e) * geo.D;
  StrainStress out;
  out.strain = 0.5 * (F.transpose() * F - geo.C0);
  out.stress = formulation_ == Formulation::kEnhanced
                   ? StressFromVoigt((d_full_ + d_axis_) * ToVoigt(out.strain))
                   : StVenantKirchhoff(out.strain, material_.lambda(), material_.mu());
  return out;
}

}  // namespace ancf
