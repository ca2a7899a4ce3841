// Precomputation and kernels of the tapered ANCF beam element (see beam_element.hpp).
#include "engine/element/beam_element.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <Eigen/Eigenvalues>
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
  // M = sum_r sigma_r u_r u_r^T over the eigenvalues that are not round-off.
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(m);
  const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
  for (int r = 0; r < 3; ++r) {
    if (std::abs(eig.eigenvalues()(r)) <= 1e-14 * scale) continue;
    law.sigma(law.rank) = eig.eigenvalues()(r);
    law.u.col(law.rank) = eig.eigenvectors().col(r);
    ++law.rank;
  }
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
  if (formulation_ == Formulation::kEnhanced) {
    EvaluateBlocks<false, false>(*blocks_, law_full_, e, nullptr, 0.0, nullptr, nullptr, 0.0, 0.0, &U);
    EvaluateBlocks<false, false>(*axis_blocks_, law_axis_, e, nullptr, 0.0, nullptr, nullptr, 0.0, 0.0, &U);
  } else {
    EvaluateBlocks<true, false>(*blocks_, law_iso_, e, nullptr, 0.0, nullptr, nullptr, 0.0, 0.0, &U);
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

double BeamElement::Evaluate(const Vec24& e, const Vec24* v, double wK, double wC, Vec24* f, Mat24* H) const {
  const double alpha = material_.damping;
  if (v && alpha > 0.0) {
    if (formulation_ == Formulation::kEnhanced) {
      return std::min(EvaluateBlocks<false, true>(*blocks_, law_full_, e, v, alpha, f, H, wK, wC, nullptr),
                      EvaluateBlocks<false, true>(*axis_blocks_, law_axis_, e, v, alpha, f, H, wK, wC, nullptr));
    }
    return EvaluateBlocks<true, true>(*blocks_, law_iso_, e, v, alpha, f, H, wK, wC, nullptr);
  }
  if (formulation_ == Formulation::kEnhanced) {
    return std::min(EvaluateBlocks<false, false>(*blocks_, law_full_, e, nullptr, 0.0, f, H, wK, 0.0, nullptr),
                    EvaluateBlocks<false, false>(*axis_blocks_, law_axis_, e, nullptr, 0.0, f, H, wK, 0.0, nullptr));
  }
  return EvaluateBlocks<true, false>(*blocks_, law_iso_, e, nullptr, 0.0, f, H, wK, 0.0, nullptr);
}

template <bool kIsotropic, bool kDamped, int P>
double BeamElement::EvaluateBlocks(const std::vector<PointBlockOf<P>>& blocks, const Law& law, const Vec24& e,
                                   const Vec24* v, double alpha, Vec24* f, Mat24* H, double wK, double wC,
                                   double* U) const {
  // Per block of P points, in structure-of-arrays form (column i, segment a of a 3P x 3 matrix
  // holds F_ia at the P points): F = D X^T with one fixed-size product, the metric, strain and
  // w S by array operations, and the force f^T = D^T (F w S) with one more product.
  // The law S = Lambda tr(E) I + 2 M o E (M symmetric; isotropic: Lambda = lambda, M = mu).
  // Tangent (docs/theory.md §3.3), for coordinates (k, i), (l, j) (node-major 3k + i):
  //   K = Lambda sum_g w g_ik g_jl + sum_ab M_ab sum_g w (h^a_jk h^b_il + D_ak D_al F_ib F_jb)
  //       + delta_ij sum_g w (D S D^T)_kl,
  // with g = F D^T (3 x 8) and h^a_jk = F_ja D_ak. The h terms are Gram matrices: with
  // M = sum_r sigma_r u_r u_r^T they are sum_r sigma_r Gamma(F diag(u_r) D^T), and for the
  // isotropic law (u = (1, 1, 1)) the one Gamma(g) of the Lambda term. Per block: the Gram
  // products, the packed (D D^T) x (F F^T) term, the geometric 8 x 8; no strain-derivative
  // matrices.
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
  double msym[6];                 // M in the order of kSym
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) msym[kSym[a][b]] = law.m(a, b);
  }
  // kDamped: v != nullptr and alpha > 0 (a template flag, so that the elastic kernel carries no
  // damping code).
  constexpr bool damped = kDamped;
  const bool cross = damped && H && wK != 0.0;  // the d/de of the damping stress
  const bool need_g = kIsotropic || lambda != 0.0;
  const Eigen::Matrix<double, 8, 3> xt = AsNodalVectors(e).transpose();
  Eigen::Matrix<double, 8, 3> vt;
  if constexpr (damped) vt = AsNodalVectors(*v).transpose();
  Eigen::Matrix<double, 8, 3> ft = Eigen::Matrix<double, 8, 3>::Zero();  // force: ft(k, i) = f(3k + i)
  Mat24 gram_l, gram_m;                 // lower triangles: Gamma(g); sum_r sigma_r Gamma(h_r)
  Mat24 gram_x, gram_mx;                // damping, full: sum w G^T Gd; sum_r sigma_r Hd_r^T H_r
  Eigen::Matrix<double, 36, 6> dd_ff;   // (k <= l, i <= j): sum_g w sum_ab M_ab D_ak D_al F_ib F_jb
  Eigen::Matrix<double, 36, 9> dd_ffx;  // (k <= l, 3 i + j): the same with (F, Fd)
  Mat8 geometric;                       // sum_g w D S D^T
  if (H) {
    gram_l.setZero();
    if (!kIsotropic) gram_m.setZero();
    dd_ff.setZero();
    geometric.setZero();
  }
  if (cross) {
    gram_x.setZero();
    if (!kIsotropic) gram_mx.setZero();
    dd_ffx.setZero();
  }
  double min_det = std::numeric_limits<double>::infinity();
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
      if (U) {
        *U += 0.5 * ((E[0] * sw[0] + E[1] * sw[1] + E[2] * sw[2]).sum() +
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
      min_det = std::min(min_det, det.head(b.count).minCoeff());
    }
    if (f) {
      Block3 Pw;  // first Piola stress times w: Pw(a P + g, i) = w (F S)_ia
      for (int i = 0; i < 3; ++i) {
        for (int a = 0; a < 3; ++a) {
          Pw.col(i).template segment<P>(a * P) =
              (F[i][0] * sw[kSym[0][a]] + F[i][1] * sw[kSym[1][a]] + F[i][2] * sw[kSym[2][a]]).matrix();
        }
      }
      ft.noalias() += b.d.transpose().lazyProduct(Pw);
    }
    if (!H) continue;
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
    if (need_g) {
      Gram G;  // sqrt(w) g_ik
      gram_factor(F, 1.0, 1.0, 1.0, G);
      gram_l.selfadjointView<Eigen::Lower>().rankUpdate(G.transpose());
      if (cross) {
        Gram Gd;
        gram_factor(Fd, 1.0, 1.0, 1.0, Gd);
        gram_x.noalias() += G.transpose().lazyProduct(Gd);
      }
    }
    if constexpr (!kIsotropic) {
      for (int r = 0; r < law.rank; ++r) {
        Gram G;  // sqrt(w) sum_a u_a F_ja D_ak
        gram_factor(F, law.u(0, r), law.u(1, r), law.u(2, r), G);
        gram_m.selfadjointView<Eigen::Lower>().rankUpdate(G.transpose(), law.sigma(r));
        if (cross) {
          Gram Gd;
          gram_factor(Fd, law.u(0, r), law.u(1, r), law.u(2, r), Gd);
          gram_mx.noalias() += law.sigma(r) * Gd.transpose().lazyProduct(G);
        }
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
      dd_ff.noalias() += dd.transpose().lazyProduct(ff);
      if (cross) {
        Eigen::Matrix<double, P, 9> ffx;  // w mu (F Fd^T)_ij
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) {
            ffx.col(3 * i + j) = (mu * b.w * (F[i][0] * Fd[j][0] + F[i][1] * Fd[j][1] + F[i][2] * Fd[j][2])).matrix();
          }
        }
        dd_ffx.noalias() += dd.transpose().lazyProduct(ffx);
      }
    } else {
      // Stacked over a: D_ak D_al and w sum_b M_ab F_ib F_jb.
      Eigen::Matrix<double, 3 * P, 36> dd;
      Eigen::Matrix<double, 3 * P, 6> ff;
      for (int a = 0; a < 3; ++a) {
        for (int k = 0; k < kShapeFunctions; ++k) {
          for (int l = k; l < kShapeFunctions; ++l)
            dd.col(PairIndex(k, l)).template segment<P>(a * P) = (Dc(a, k) * Dc(a, l)).matrix();
        }
        const double m0 = law.m(a, 0), m1 = law.m(a, 1), m2 = law.m(a, 2);
        for (int i = 0; i < 3; ++i) {
          for (int j = i; j < 3; ++j) {
            ff.col(kSym[i][j]).template segment<P>(a * P) =
                (b.w * (m0 * F[i][0] * F[j][0] + m1 * F[i][1] * F[j][1] + m2 * F[i][2] * F[j][2])).matrix();
          }
        }
      }
      dd_ff.noalias() += dd.transpose().lazyProduct(ff);
      if (cross) {
        Eigen::Matrix<double, 3 * P, 9> ffx;  // segment a: w sum_b M_ab F_ib Fd_jb
        for (int a = 0; a < 3; ++a) {
          const double m0 = law.m(a, 0), m1 = law.m(a, 1), m2 = law.m(a, 2);
          for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
              ffx.col(3 * i + j).template segment<P>(a * P) =
                  (b.w * (m0 * F[i][0] * Fd[j][0] + m1 * F[i][1] * Fd[j][1] + m2 * F[i][2] * Fd[j][2])).matrix();
            }
          }
        }
        dd_ffx.noalias() += dd.transpose().lazyProduct(ffx);
      }
    }
    Eigen::Matrix<double, 3 * P, 8> sd;  // segment c of column k: sum_a w S_ca D_ak
    for (int k = 0; k < kShapeFunctions; ++k) {
      for (int c = 0; c < 3; ++c) {
        sd.col(k).template segment<P>(c * P) =
            (sw[kSym[c][0]] * Dc(0, k) + sw[kSym[c][1]] * Dc(1, k) + sw[kSym[c][2]] * Dc(2, k)).matrix();
      }
    }
    geometric.noalias() += b.d.transpose().lazyProduct(sd);
  }
  if (f) {
    for (int k = 0; k < kShapeFunctions; ++k) f->segment<3>(3 * k) += ft.row(k).transpose();
  }
  if (H) {
    // Blocks (k, l) with k >= l from the lower triangles; the tangent is symmetric. Entry (i, j)
    // of block (k, l): Lambda Gamma_l(3k+i, 3l+j) + Gamma_m(3k+j, 3l+i) (isotropic:
    // mu Gamma_l(3k+j, 3l+i)) + the packed term + delta_ij geometric(k, l). Scalar loops: as
    // Eigen expressions of 3 x 3 blocks g++ 12 left a per-coefficient call here.
    const double w_mat = wK + (damped ? wC * alpha : 0.0);  // weight of the material part
    // Block (k, l) from the Gram entries gl(i, j) = Gamma_l(3k+i, 3l+j), gm likewise.
    const auto add_block = [&](int k, int l, const auto& gl, const auto& gm) {
      const int kl = PairIndex(k, l);
      double K[3][3];
      for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 3; ++i) {
          const double m_term = kIsotropic ? mu * gl(j, i) : gm(j, i);
          const double l_term = (kIsotropic || lambda != 0.0) ? lambda * gl(i, j) : 0.0;
          K[j][i] = w_mat * (l_term + m_term + dd_ff(kl, kSym[i][j])) + (i == j ? wK * geometric(k, l) : 0.0);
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
          l, l, [&](int i, int j) { return i >= j ? gram_l(3 * l + i, 3 * l + j) : gram_l(3 * l + j, 3 * l + i); },
          [&](int i, int j) { return i >= j ? gram_m(3 * l + i, 3 * l + j) : gram_m(3 * l + j, 3 * l + i); });
      for (int k = l + 1; k < kShapeFunctions; ++k) {
        add_block(
            k, l, [&](int i, int j) { return gram_l(3 * k + i, 3 * l + j); },
            [&](int i, int j) { return gram_m(3 * k + i, 3 * l + j); });
      }
    }
    // The damping stress's d/de, every block (not symmetric).
    if (cross) {
      const double w_x = wK * alpha;
      for (int l = 0; l < kShapeFunctions; ++l) {
        for (int k = 0; k < kShapeFunctions; ++k) {
          const int kl = PairIndex(k, l);
          for (int j = 0; j < 3; ++j) {
            for (int i = 0; i < 3; ++i) {
              const double l_term = need_g ? lambda * gram_x(3 * k + i, 3 * l + j) : 0.0;
              const double m_term = kIsotropic ? mu * gram_x(3 * l + i, 3 * k + j) : gram_mx(3 * k + j, 3 * l + i);
              (*H)(3 * k + i, 3 * l + j) += w_x * (l_term + m_term + dd_ffx(kl, 3 * i + j));
            }
          }
        }
      }
    }
  }
  return min_det;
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
