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

BeamElement::Law BeamElement::MakeLaw(double lambda, const Mat3& m) {
  Law law;
  law.lambda = lambda;
  law.m = m;
  // M = sigma u u^T + diag(d): sigma u_a u_b = M_ab off the diagonal (sigma = +-1), which takes
  // off-diagonal moduli all zero (no Gram term) or all nonzero with a product of either sign.
  const double m01 = m(0, 1), m02 = m(0, 2), m12 = m(1, 2);
  const double product = m01 * m02 * m12;
  if (product != 0.0) {
    law.sigma = product > 0.0 ? 1.0 : -1.0;
    law.u(0) = std::sqrt(law.sigma * m01 * m02 / m12);
    law.u(1) = law.sigma * m01 / law.u(0);
    law.u(2) = law.sigma * m02 / law.u(0);
  } else if (m01 != 0.0 || m02 != 0.0 || m12 != 0.0) {
    throw std::logic_error("material law: the off-diagonal moduli must be all zero or all nonzero");
  }
  const Vec3 d = m.diagonal() - law.sigma * law.u.cwiseAbs2();
  law.packed = m;
  law.packed.diagonal() += d;
  return law;
}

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

  law_iso_ = MakeLaw(material_.lambda(), Mat3::Constant(material_.mu()));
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
void BeamElement::AddPoint(std::vector<PointBlockOf<P>>& blocks, const PointGeometry& geo, double w) {
  if (blocks.empty() || blocks.back().count == P) {
    PointBlockOf<P>& b = blocks.emplace_back();
    b.d.setZero();
    b.w.setZero();
    b.c0.setZero();
  }
  PointBlockOf<P>& b = blocks.back();
  const int g = b.count++;
  for (int a = 0; a < 3; ++a) b.d.row(a * P + g) = geo.D.col(a).transpose();
  b.w(g) = w;
  b.c0.row(g) << geo.C0(0, 0), geo.C0(1, 1), geo.C0(2, 2), geo.C0(1, 2), geo.C0(0, 2), geo.C0(0, 1);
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

namespace {

// Index of the symmetric pair (a, b) in the order [11, 22, 33, 23, 13, 12] of PointBlock::c0.
constexpr int kSym[3][3] = {{0, 5, 4}, {5, 1, 3}, {4, 3, 2}};

// Packed index of the shape-function pair k <= l (36 pairs).
constexpr int PairIndex(int k, int l) { return k <= l ? k * 8 - k * (k - 1) / 2 + (l - k) : PairIndex(l, k); }

}  // namespace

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

// Sums over the Gauss points of one evaluation (EvaluateBlocks), turned into f and H once
// (Finish): the enhanced formulation's two laws add into one set.
struct BeamElement::Sums {
  Eigen::Matrix<double, 8, 3> ft;       // force: ft(k, i) = f(3k + i)
  Mat24 gram_l, gram_m;                 // lower triangles: Lambda Gamma(g), sigma Gamma(h_u) (isotropic: Gamma(g))
  Mat24 gram_x, gram_mx;                // damping, full: Lambda sum w G^T Gd, sigma Hd_u^T H_u (isotropic: G^T Gd)
  Eigen::Matrix<double, 36, 6> dd_ff;   // (k <= l, i <= j): sum_g w sum_ab M'_ab D_ak D_al F_ib F_jb
  Eigen::Matrix<double, 36, 9> dd_ffx;  // (k <= l, 3 i + j): the same with (F, Fd)
  Mat8 geometric;                       // sum_g w D S D^T
  double U = 0.0;                       // elastic strain energy [J]
  double min_det = std::numeric_limits<double>::infinity();
  bool force, tangent, cross, energy;  // which sums are wanted (cross: the damping stress's d/de)
  // isotropic: gram_m and gram_mx are not used.
  Sums(bool isotropic, bool force_, bool tangent_, bool cross_, bool energy_)
      : force(force_), tangent(tangent_), cross(cross_), energy(energy_) {
    if (force) ft.setZero();
    if (tangent) {
      gram_l.setZero();
      if (!isotropic) gram_m.setZero();
      dd_ff.setZero();
      geometric.setZero();
    }
    if (cross) {
      gram_x.setZero();
      if (!isotropic) gram_mx.setZero();
      dd_ffx.setZero();
    }
  }
};

double BeamElement::Evaluate(const Vec24& e, const Vec24* v, double wK, double wC, Vec24* f, Mat24* H,
                             double* U) const {
  const bool damped = v && material_.damping > 0.0;
  const bool isotropic = formulation_ != Formulation::kEnhanced;
  Sums s(isotropic, f != nullptr, H != nullptr, damped && H && wK != 0.0, U != nullptr);
  if (isotropic) {
    damped ? EvaluateLaws<true, true>(e, v, wK, wC, s, f, H) : EvaluateLaws<true, false>(e, nullptr, wK, 0.0, s, f, H);
  } else {
    damped ? EvaluateLaws<false, true>(e, v, wK, wC, s, f, H)
           : EvaluateLaws<false, false>(e, nullptr, wK, 0.0, s, f, H);
  }
  if (U) *U = s.U;
  return s.min_det;
}

template <bool kIsotropic, bool kDamped>
void BeamElement::EvaluateLaws(const Vec24& e, const Vec24* v, double wK, double wC, Sums& s, Vec24* f,
                               Mat24* H) const {
  if constexpr (kIsotropic) {
    EvaluateBlocks<true, kDamped>(*blocks_, law_iso_, e, v, s);
  } else {
    EvaluateBlocks<false, kDamped>(*blocks_, law_full_, e, v, s);
    EvaluateBlocks<false, kDamped>(*axis_blocks_, law_axis_, e, v, s);
  }
  Finish<kIsotropic, kDamped>(s, wK, wC, f, H);
}

template <bool kIsotropic, bool kDamped, int P>
void BeamElement::EvaluateBlocks(const std::vector<PointBlockOf<P>>& blocks, const Law& law, const Vec24& e,
                                 const Vec24* v, Sums& s) const {
  // Per block of P points, in structure-of-arrays form (column i, segment a of a 3P x 3 matrix
  // holds F_ia at the P points): F = D X^T with one fixed-size product, the metric, strain and
  // w S by array operations, and the force f^T = D^T (F w S) with one more product.
  // The law S = Lambda tr(E) I + 2 M o E (M symmetric; isotropic: Lambda = lambda, M = mu).
  // Tangent (docs/theory.md §3.3), for coordinates (k, i), (l, j) (node-major 3k + i):
  //   K = Lambda sum_g w g_ik g_jl + sum_ab M_ab sum_g w (h^a_jk h^b_il + D_ak D_al F_ib F_jb)
  //       + delta_ij sum_g w (D S D^T)_kl,
  // with g = F D^T (3 x 8) and h^a_jk = F_ja D_ak. With M = sigma u u^T + diag(d) (MakeLaw) the
  // h terms are one Gram matrix sigma Gamma(F diag(u) D^T) plus sum_a d_a D_ak D_al F_ia F_ja,
  // which joins the packed term: its coefficients are M' = M + diag(d). For the isotropic law
  // (u = (1, 1, 1), d = 0) the one Gamma(g) of the Lambda term serves both, and M' = mu summed
  // over a first. Per block: the Gram products, the packed (D D^T) x (F F^T) term, the
  // geometric 8 x 8; no strain-derivative matrices.
  // Kelvin-Voigt damping (v, alpha > 0): S += alpha S(dE/dt) with dE/dt = sym(F^T Fd), Fd = V D^T.
  // Its d/dv is alpha times the material part above, so that part is weighted wK + wC alpha;
  // its d/de adds wK alpha X with the same terms for the pair (F, Fd) instead of (F, F):
  //   X = Lambda sum w g_ik gd_jl + sum_ab M_ab sum w (hd^a_jk h^b_il + D_ak D_al F_ib Fd_jb),
  // not symmetric (cross Gram products G^T Gd and a 9-column packed term).
  using BlockArray = Eigen::Array<double, P, 1>;
  using Block3 = Eigen::Matrix<double, 3 * P, 3>;
  using Gram = Eigen::Matrix<double, P, 24>;
  const double lambda = law.lambda;
  const double mu = law.m(0, 0);  // the isotropic M
  const double alpha = material_.damping;
  double msym[6];  // M in the order of kSym
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) msym[kSym[a][b]] = law.m(a, b);
  }
  // kDamped: v != nullptr and alpha > 0 (a template flag, so that the elastic kernel carries no
  // damping code).
  constexpr bool damped = kDamped;
  const bool cross = damped && s.cross;  // the d/de of the damping stress
  const bool need_g = kIsotropic || lambda != 0.0;
  const bool need_h = !kIsotropic && law.sigma != 0.0;
  const Eigen::Matrix<double, 8, 3> xt = AsNodalVectors(e).transpose();
  Eigen::Matrix<double, 8, 3> vt;
  if constexpr (damped) vt = AsNodalVectors(*v).transpose();
  for (const PointBlockOf<P>& b : blocks) {
    BlockArray F[3][3];  // F[i][a] = F_ia at the points
    {
      Block3 Fm;
      Fm.noalias() = b.d.lazyProduct(xt);
      for (int i = 0; i < 3; ++i) {
        for (int a = 0; a < 3; ++a) F[i][a] = Fm.col(i).template segment<P>(a * P).array();
      }
    }
    BlockArray Fd[3][3];  // the rate Fd_ia at the points (damped only)
    if constexpr (damped) {
      Block3 Fm;
      Fm.noalias() = b.d.lazyProduct(vt);
      for (int i = 0; i < 3; ++i) {
        for (int a = 0; a < 3; ++a) Fd[i][a] = Fm.col(i).template segment<P>(a * P).array();
      }
    }
    const auto Dc = [&b](int a, int k) { return b.d.col(k).template segment<P>(a * P).array(); };
    BlockArray sw[6];  // w S in the order of kSym
    {
      BlockArray E[6];
      for (int a = 0; a < 3; ++a) {
        for (int c = a; c < 3; ++c) {
          const int p = kSym[a][c];
          E[p] = 0.5 * (F[0][a] * F[0][c] + F[1][a] * F[1][c] + F[2][a] * F[2][c] - b.c0.col(p));
        }
      }
      const BlockArray ltr = lambda * (E[0] + E[1] + E[2]);
      for (int p = 0; p < 3; ++p) sw[p] = b.w * (2.0 * msym[p] * E[p] + ltr);
      for (int p = 3; p < 6; ++p) sw[p] = b.w * (2.0 * msym[p] * E[p]);
      // U = int S:E / 2 dV (the shear pairs twice), elastic.
      if (s.energy) {
        s.U += 0.5 * ((E[0] * sw[0] + E[1] * sw[1] + E[2] * sw[2]).sum() +
                      2.0 * (E[3] * sw[3] + E[4] * sw[4] + E[5] * sw[5]).sum());
      }
    }
    if constexpr (damped) {
      BlockArray Ed[6];  // dE/dt = sym(F^T Fd)
      for (int a = 0; a < 3; ++a) {
        for (int c = a; c < 3; ++c) {
          Ed[kSym[a][c]] = 0.5 * (F[0][a] * Fd[0][c] + F[1][a] * Fd[1][c] + F[2][a] * Fd[2][c] + Fd[0][a] * F[0][c] +
                                  Fd[1][a] * F[1][c] + Fd[2][a] * F[2][c]);
        }
      }
      // The same law for dE/dt, times alpha (written out as above: through a shared helper the
      // elastic force measured 15 % slower).
      const BlockArray ltr = lambda * (Ed[0] + Ed[1] + Ed[2]);
      for (int p = 0; p < 3; ++p) sw[p] += (alpha * b.w) * (2.0 * msym[p] * Ed[p] + ltr);
      for (int p = 3; p < 6; ++p) sw[p] += (alpha * b.w) * (2.0 * msym[p] * Ed[p]);
    }
    {
      const BlockArray det = F[0][0] * (F[1][1] * F[2][2] - F[1][2] * F[2][1]) -
                             F[0][1] * (F[1][0] * F[2][2] - F[1][2] * F[2][0]) +
                             F[0][2] * (F[1][0] * F[2][1] - F[1][1] * F[2][0]);
      s.min_det = std::min(s.min_det, det.head(b.count).minCoeff());
    }
    if (s.force) {
      Block3 Pw;  // first Piola stress times w: Pw(a P + g, i) = w (F S)_ia
      for (int i = 0; i < 3; ++i) {
        for (int a = 0; a < 3; ++a) {
          Pw.col(i).template segment<P>(a * P) =
              (F[i][0] * sw[kSym[0][a]] + F[i][1] * sw[kSym[1][a]] + F[i][2] * sw[kSym[2][a]]).matrix();
        }
      }
      s.ft.noalias() += b.d.transpose().lazyProduct(Pw);
    }
    if (!s.tangent) continue;
    const BlockArray sqrt_w = b.w.sqrt();
    // Column 3k + i of the Gram factor of (u, X): sqrt(w) sum_a u_a X_ia D_ak at the points.
    const auto gram_factor = [&](const BlockArray(&X)[3][3], double u0, double u1, double u2, Gram& G) {
      for (int k = 0; k < kShapeFunctions; ++k) {
        for (int i = 0; i < 3; ++i) {
          G.col(3 * k + i) =
              (sqrt_w * (u0 * X[i][0] * Dc(0, k) + u1 * X[i][1] * Dc(1, k) + u2 * X[i][2] * Dc(2, k))).matrix();
        }
      }
    };
    // The isotropic Gram matrix is unweighted (it serves lambda and mu), the others carry their
    // factor Lambda or sigma.
    const double l_weight = kIsotropic ? 1.0 : lambda;
    if (need_g) {
      Gram G;  // sqrt(w) g_ik
      gram_factor(F, 1.0, 1.0, 1.0, G);
      s.gram_l.template selfadjointView<Eigen::Lower>().rankUpdate(G.transpose(), l_weight);
      if (cross) {
        Gram Gd;
        gram_factor(Fd, 1.0, 1.0, 1.0, Gd);
        s.gram_x.noalias() += l_weight * G.transpose().lazyProduct(Gd);
      }
    }
    if (need_h) {
      Gram G;  // sqrt(w) sum_a u_a F_ja D_ak
      gram_factor(F, law.u(0), law.u(1), law.u(2), G);
      s.gram_m.template selfadjointView<Eigen::Lower>().rankUpdate(G.transpose(), law.sigma);
      if (cross) {
        Gram Gd;
        gram_factor(Fd, law.u(0), law.u(1), law.u(2), Gd);
        s.gram_mx.noalias() += law.sigma * Gd.transpose().lazyProduct(G);
      }
    }
    if constexpr (kIsotropic) {
      Eigen::Matrix<double, P, 6> ff;  // w mu (F F^T)_ij
      for (int i = 0; i < 3; ++i) {
        for (int j = i; j < 3; ++j) {
          ff.col(kSym[i][j]) = (mu * b.w * (F[i][0] * F[j][0] + F[i][1] * F[j][1] + F[i][2] * F[j][2])).matrix();
        }
      }
      Eigen::Matrix<double, P, 36> dd;  // (D D^T)_kl, k <= l
      for (int k = 0; k < kShapeFunctions; ++k) {
        for (int l = k; l < kShapeFunctions; ++l) {
          dd.col(PairIndex(k, l)) = (Dc(0, k) * Dc(0, l) + Dc(1, k) * Dc(1, l) + Dc(2, k) * Dc(2, l)).matrix();
        }
      }
      s.dd_ff.noalias() += dd.transpose().lazyProduct(ff);
      if (cross) {
        Eigen::Matrix<double, P, 9> ffx;  // w mu (F Fd^T)_ij
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) {
            ffx.col(3 * i + j) = (mu * b.w * (F[i][0] * Fd[j][0] + F[i][1] * Fd[j][1] + F[i][2] * Fd[j][2])).matrix();
          }
        }
        s.dd_ffx.noalias() += dd.transpose().lazyProduct(ffx);
      }
    } else {
      // Stacked over a: D_ak D_al and w sum_b M'_ab F_ib F_jb.
      Eigen::Matrix<double, 3 * P, 36> dd;
      Eigen::Matrix<double, 3 * P, 6> ff;
      for (int a = 0; a < 3; ++a) {
        for (int k = 0; k < kShapeFunctions; ++k) {
          for (int l = k; l < kShapeFunctions; ++l)
            dd.col(PairIndex(k, l)).template segment<P>(a * P) = (Dc(a, k) * Dc(a, l)).matrix();
        }
        const double m0 = law.packed(a, 0), m1 = law.packed(a, 1), m2 = law.packed(a, 2);
        for (int i = 0; i < 3; ++i) {
          for (int j = i; j < 3; ++j) {
            ff.col(kSym[i][j]).template segment<P>(a * P) =
                (b.w * (m0 * F[i][0] * F[j][0] + m1 * F[i][1] * F[j][1] + m2 * F[i][2] * F[j][2])).matrix();
          }
        }
      }
      s.dd_ff.noalias() += dd.transpose().lazyProduct(ff);
      if (cross) {
        Eigen::Matrix<double, 3 * P, 9> ffx;  // segment a: w sum_b M'_ab F_ib Fd_jb
        for (int a = 0; a < 3; ++a) {
          const double m0 = law.packed(a, 0), m1 = law.packed(a, 1), m2 = law.packed(a, 2);
          for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
              ffx.col(3 * i + j).template segment<P>(a * P) =
                  (b.w * (m0 * F[i][0] * Fd[j][0] + m1 * F[i][1] * Fd[j][1] + m2 * F[i][2] * Fd[j][2])).matrix();
            }
          }
        }
        s.dd_ffx.noalias() += dd.transpose().lazyProduct(ffx);
      }
    }
    Eigen::Matrix<double, 3 * P, 8> sd;  // segment c of column k: sum_a w S_ca D_ak
    for (int k = 0; k < kShapeFunctions; ++k) {
      for (int c = 0; c < 3; ++c) {
        sd.col(k).template segment<P>(c * P) =
            (sw[kSym[c][0]] * Dc(0, k) + sw[kSym[c][1]] * Dc(1, k) + sw[kSym[c][2]] * Dc(2, k)).matrix();
      }
    }
    s.geometric.noalias() += b.d.transpose().lazyProduct(sd);
  }
}

template <bool kIsotropic, bool kDamped>
void BeamElement::Finish(const Sums& s, double wK, double wC, Vec24* f, Mat24* H) const {
  if (f) {
    for (int k = 0; k < kShapeFunctions; ++k) f->segment<3>(3 * k) += s.ft.row(k).transpose();
  }
  if (!H) return;
  // Blocks (k, l) with k >= l from the lower triangles; the tangent is symmetric. Entry (i, j)
  // of block (k, l): Gamma_l(3k+i, 3l+j) + Gamma_m(3k+j, 3l+i) (isotropic: lambda and mu
  // times the one Gamma_l) + the packed term + delta_ij geometric(k, l). Scalar loops: as
  // Eigen expressions of 3 x 3 blocks g++ 12 left a per-coefficient call here.
  const double lambda = law_iso_.lambda, mu = law_iso_.m(0, 0);
  const double alpha = material_.damping;
  const double w_mat = wK + (kDamped ? wC * alpha : 0.0);  // weight of the material part
  // Block (k, l) from the Gram entries gl(i, j) = Gamma_l(3k+i, 3l+j), gm likewise.
  const auto add_block = [&](int k, int l, const auto& gl, const auto& gm) {
    const int kl = PairIndex(k, l);
    double K[3][3];
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) {
        const double g_terms = kIsotropic ? lambda * gl(i, j) + mu * gl(j, i) : gl(i, j) + gm(j, i);
        K[j][i] = w_mat * (g_terms + s.dd_ff(kl, kSym[i][j])) + (i == j ? wK * s.geometric(k, l) : 0.0);
      }
    }
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < 3; ++i) (*H)(3 * k + i, 3 * l + j) += K[j][i];
    }
    if (k == l) return;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) (*H)(3 * l + j, 3 * k + i) += K[j][i];
    }
  };
  for (int l = 0; l < kShapeFunctions; ++l) {
    // Diagonal blocks of the Gram matrices hold only their lower triangle.
    add_block(
        l, l, [&](int i, int j) { return i >= j ? s.gram_l(3 * l + i, 3 * l + j) : s.gram_l(3 * l + j, 3 * l + i); },
        [&](int i, int j) { return i >= j ? s.gram_m(3 * l + i, 3 * l + j) : s.gram_m(3 * l + j, 3 * l + i); });
    for (int k = l + 1; k < kShapeFunctions; ++k) {
      add_block(
          k, l, [&](int i, int j) { return s.gram_l(3 * k + i, 3 * l + j); },
          [&](int i, int j) { return s.gram_m(3 * k + i, 3 * l + j); });
    }
  }
  // The damping stress's d/de, every block (not symmetric).
  if (kDamped && s.cross) {
    const double w_x = wK * alpha;
    for (int l = 0; l < kShapeFunctions; ++l) {
      for (int k = 0; k < kShapeFunctions; ++k) {
        const int kl = PairIndex(k, l);
        for (int j = 0; j < 3; ++j) {
          for (int i = 0; i < 3; ++i) {
            const double g_terms = kIsotropic
                                       ? lambda * s.gram_x(3 * k + i, 3 * l + j) + mu * s.gram_x(3 * l + i, 3 * k + j)
                                       : s.gram_x(3 * k + i, 3 * l + j) + s.gram_mx(3 * k + j, 3 * l + i);
            (*H)(3 * k + i, 3 * l + j) += w_x * (g_terms + s.dd_ffx(kl, 3 * i + j));
          }
        }
      }
    }
  }
}

StrainStress BeamElement::CalcStrainStress(const Vec24& e, double xi, double eta, double zeta) const {
  const PointGeometry geo = Geometry(xi, eta, zeta);
  const Mat3 F = AsNodalVectors(e) * geo.D;
  StrainStress out;
  out.strain = 0.5 * (F.transpose() * F - geo.C0);
  out.stress = formulation_ == Formulation::kEnhanced
                   ? Mat3(law_full_.Stress(out.strain) + law_axis_.Stress(out.strain))
                   : law_iso_.Stress(out.strain);
  return out;
}

}  // namespace ancf
