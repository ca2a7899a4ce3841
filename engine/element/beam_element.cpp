// Precomputation and kernels of the tapered ANCF beam element (see beam_element.hpp).
#include "engine/element/beam_element.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <Eigen/LU>

#include "engine/base/format.hpp"

namespace ancf {
namespace {

// Mass and gravity use the element's rule, at least 4 x 2 x 2 points, as the paper does: exact
// on uniform sections (integrands of degree <= 6 in xi, <= 2 in eta and zeta); on a tapered
// section the degree-8 terms of s_i s_j a(xi) b(xi) are integrated approximately. The paper's
// Table 1 (one element, second bending mode) is reproduced only with this rule: an exact
// 5-point mass shifts that frequency by 1 %.
Quadrature MassQuadrature(const Quadrature& q) { return {std::max(q.nx, 4), std::max(q.ny, 2), std::max(q.nz, 2)}; }

}  // namespace

kernel::Law BeamElement::MakeLaw(double lambda, const Mat3& m) {
  kernel::Law law;
  law.lambda = lambda;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) law.m[a][b] = m(a, b);
  }
  // M = sigma u u^T + diag(d): sigma u_a u_b = M_ab off the diagonal (sigma = +-1), which takes
  // off-diagonal moduli all zero (no Gram term) or all nonzero with a product of either sign.
  const double m01 = m(0, 1), m02 = m(0, 2), m12 = m(1, 2);
  const double product = m01 * m02 * m12;
  if (product != 0.0) {
    law.sigma = product > 0.0 ? 1.0 : -1.0;
    law.u[0] = std::sqrt(law.sigma * m01 * m02 / m12);
    law.u[1] = law.sigma * m01 / law.u[0];
    law.u[2] = law.sigma * m02 / law.u[0];
  } else if (m01 != 0.0 || m02 != 0.0 || m12 != 0.0) {
    throw std::logic_error("material law: the off-diagonal moduli must be all zero or all nonzero");
  }
  // The packed coefficients M + diag(d), d = diag(M) - sigma u o u.
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) law.packed[a][b] = m(a, b);
    law.packed[a][a] += m(a, a) - law.sigma * law.u[a] * law.u[a];
  }
  return law;
}

namespace {

// The stress of a kernel law.
Mat3 LawStress(const kernel::Law& law, const Mat3& E) {
  Mat3 S = law.lambda * E.trace() * Mat3::Identity();
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) S(a, b) += 2.0 * law.m[a][b] * E(a, b);
  }
  return S;
}

}  // namespace

BeamElement::BeamElement(const Vec24& e0, const Section& section, const Material& material, Taper taper,
                         const Quadrature& quadrature, Formulation formulation, double length)
    : e0_(e0),
      section_(section),
      material_(material),
      taper_(taper),
      quadrature_(quadrature),
      formulation_(formulation) {
  Validate(section_);
  Validate(material_);
  Validate(quadrature_);
  if (!e0_.allFinite()) throw std::invalid_argument("element reference coordinates: must be finite");
  length_ = length > 0.0 ? length : (e0_.segment<3>(12) - e0_.segment<3>(0)).norm();
  if (!(length_ > 0.0) || !std::isfinite(length_)) {
    throw std::invalid_argument("element length = 0 m: the two nodes coincide; must be > 0");
  }

  // Stiffness rule: Gauss-Legendre points mapped to xi in [0,1], eta, zeta in [-1/2, 1/2].
  const GaussRule1D gx = GaussLegendre(quadrature_.nx);
  const GaussRule1D gy = GaussLegendre(quadrature_.ny);
  const GaussRule1D gz = GaussLegendre(quadrature_.nz);
  std::vector<PointBlock> blocks;
  std::vector<AxisBlock> axis_blocks;
  for (int i = 0; i < quadrature_.nx; ++i) {
    for (int j = 0; j < quadrature_.ny; ++j) {
      for (int k = 0; k < quadrature_.nz; ++k) {
        const double xi = 0.5 * (gx.points[i] + 1.0);
        const double eta = 0.5 * gy.points[j];
        const double zeta = 0.5 * gz.points[k];
        const PointGeometry geo = Geometry(xi, eta, zeta);
        AddPoint(blocks, geo, 0.125 * gx.weights[i] * gy.weights[j] * gz.weights[k] * geo.det_j0);
      }
    }
  }

  law_full_ = MakeLaw(material_.lambda(), Mat3::Constant(material_.mu()));
  // Enhanced formulation: D0 on the full rule, Dv on the beam axis (weight = section area x l).
  // As laws S = Lambda tr(E) I + 2 M o E: D0 has Lambda = 0, M_aa = E/2 and the shears mu (23)
  // and k mu (12, 13); Dv has Lambda = lambda, M = (mu - E/2) I.
  if (formulation_ == Formulation::kEnhanced) {
    const double E = material_.E, lambda = material_.lambda(), mu = material_.mu();
    const double k = 10.0 * (1.0 + material_.nu) / (12.0 + 11.0 * material_.nu);
    Mat3 m_full;
    m_full << 0.5 * E, k * mu, k * mu, k * mu, 0.5 * E, mu, k * mu, mu, 0.5 * E;
    law_full_ = MakeLaw(0.0, m_full);
    law_axis_ = MakeLaw(lambda, (mu - 0.5 * E) * Mat3::Identity());
    for (int i = 0; i < quadrature_.nx; ++i) {
      const PointGeometry geo = Geometry(0.5 * (gx.points[i] + 1.0), 0.0, 0.0);
      AddPoint(axis_blocks, geo, 0.5 * gx.weights[i] * geo.det_j0);
    }
  }

  // A straight element's exact zeros: dN_k/dX_a = 0 off the rows kAxisRow for the rows a from
  // first_row on, at every point of a rule.
  const auto zero_off_axis_rows = [](const auto& rule, int first_row) {
    for (const auto& b : rule) {
      constexpr int P = sizeof(b.w) / sizeof(b.w[0]);
      for (int k = 0; k < 8; ++k) {
        for (int a = first_row; a < 3; ++a) {
          for (int g = 0; g < b.count; ++g) {
            if (a != kernel::kAxisRow[k] && b.d[k * 3 * P + a * P + g] != 0.0) return false;
          }
        }
      }
    }
    return true;
  };
  // The sparse axis gradients (kernel::Element::straight_axis): every row, at every axis point.
  straight_axis_ = !axis_blocks.empty() && law_axis_.sigma == 0.0 && zero_off_axis_rows(axis_blocks, 0);
  // The section rows y and z at every point, both rules (kernel::Element::straight_blocks).
  straight_blocks_ = zero_off_axis_rows(blocks, 1) && zero_off_axis_rows(axis_blocks, 1);
  blocks_ = std::make_shared<const std::vector<PointBlock>>(std::move(blocks));
  axis_blocks_ = std::make_shared<const std::vector<AxisBlock>>(std::move(axis_blocks));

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

bool BeamElement::IsTranslationOf(const Vec24& e0) const {
  // Slopes equal, and node B - node A equal, to round-off of the element length.
  const double tol = kTranslationTolerance * length_;
  for (int node = 0; node < 2; ++node) {
    if ((e0.segment<9>(12 * node + 3) - e0_.segment<9>(12 * node + 3)).cwiseAbs().maxCoeff() > kTranslationTolerance) {
      return false;
    }
  }
  return ((e0.segment<3>(12) - e0.segment<3>(0)) - (e0_.segment<3>(12) - e0_.segment<3>(0))).cwiseAbs().maxCoeff() <=
         tol;
}

BeamElement BeamElement::Translated(const Vec24& e0) const {
  if (!IsTranslationOf(e0)) {
    throw std::invalid_argument("element reference: not a translation of the element it is to share data with");
  }
  BeamElement copy(*this);
  copy.e0_ = e0;
  return copy;
}

template <int P>
void BeamElement::AddPoint(std::vector<kernel::Points<P>>& blocks, const PointGeometry& geo, double w) {
  if (blocks.empty() || blocks.back().count == P) blocks.emplace_back();  // zero-initialized
  kernel::Points<P>& b = blocks.back();
  const int g = b.count++;
  for (int a = 0; a < 3; ++a) {
    for (int k = 0; k < kShapeFunctions; ++k) b.d[k * 3 * P + a * P + g] = geo.D(k, a);
  }
  b.w[g] = w;
  const double c0[6] = {geo.C0(0, 0), geo.C0(1, 1), geo.C0(2, 2), geo.C0(1, 2), geo.C0(0, 2), geo.C0(0, 1)};
  for (int p = 0; p < 6; ++p) b.c0[p * P + g] = c0[p];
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
  double U = 0.0;
  Evaluate(e, nullptr, 0.0, 0.0, nullptr, nullptr, &U);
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

double BeamElement::CalcForce(const Vec24& e, const Vec24& v, Vec24& f) const {
  f.setZero();
  return Evaluate(e, material_.damping > 0.0 ? &v : nullptr, 0.0, 0.0, &f, nullptr);
}

void BeamElement::AddTangent(const Vec24& e, const Vec24& v, double wK, double wC, Mat24& H) const {
  // Zero weights add nothing (an undamped element under wK = 0, as in the velocity columns of
  // the GGL Jacobian): skip the whole kernel.
  if (!HasTangent(wK, wC)) return;
  Evaluate(e, material_.damping > 0.0 ? &v : nullptr, wK, wC, nullptr, &H);
}

kernel::Element BeamElement::KernelElement() const {
  kernel::Element el;
  el.blocks = blocks_->data();
  el.num_blocks = static_cast<int>(blocks_->size());
  el.axis_blocks = axis_blocks_->data();
  el.num_axis_blocks = static_cast<int>(axis_blocks_->size());
  el.isotropic = formulation_ != Formulation::kEnhanced;
  el.full = &law_full_;
  el.axis = &law_axis_;
  el.straight_axis = straight_axis_;
  el.straight_blocks = straight_blocks_;
  el.alpha = material_.damping;
  return el;
}

double BeamElement::Evaluate(const Vec24& e, const Vec24* v, double wK, double wC, Vec24* f, Mat24* H,
                             double* U) const {
  kernel::Request r;
  r.e = e.data();
  r.v = v ? v->data() : nullptr;
  r.wK = wK;
  r.wC = wC;
  r.f = f ? f->data() : nullptr;
  r.H = H ? H->data() : nullptr;
  r.U = U;
  return kernel::ActiveKernel().evaluate(KernelElement(), r);
}

StrainStress BeamElement::CalcStrainStress(const Vec24& e, double xi, double eta, double zeta) const {
  const PointGeometry geo = Geometry(xi, eta, zeta);
  const Mat3 F = AsNodalVectors(e) * geo.D;
  StrainStress out;
  out.strain = 0.5 * (F.transpose() * F - geo.C0);
  out.stress = formulation_ == Formulation::kEnhanced
                   ? Mat3(LawStress(law_full_, out.strain) + LawStress(law_axis_, out.strain))
                   : LawStress(law_full_, out.strain);
  return out;
}

}  // namespace ancf
