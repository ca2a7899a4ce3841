// The element kernel, compiled once per instruction set (see kernel.hpp): include this file
// after defining ANCFDAE_KERNEL_NAMESPACE (the copy's namespace) and the macro Eigen (Eigen's
// namespace name in this copy), with no Eigen header included before.
// The tapered ANCF beam element's elastic kernel (docs/theory.md §3.3): F = sum_k e_k D_k^T at
// each Gauss point, Green-Lagrange E = (F^T F - C0) / 2, S = Lambda tr(E) I + 2 M o E
// (+ alpha S(dE/dt) with Kelvin-Voigt damping), f = int F S D^T dV and its tangent.
#ifndef ANCFDAE_KERNEL_NAMESPACE
#error "define ANCFDAE_KERNEL_NAMESPACE before including kernel_isa.inc"
#endif

#include <Eigen/Core>

#include "engine/element/kernel.hpp"

namespace ancf::kernel::ANCFDAE_KERNEL_NAMESPACE {
namespace {

// Only Eigen (under this copy's namespace) and builtins here: a std template instantiated in
// this file could be merged with another copy's by the linker.
inline double Min(double a, double b) { return b < a ? b : a; }

constexpr int kShape = 8;  // shape functions (nodal vectors) of the element

// Index of the symmetric pair (a, b) in the order [11, 22, 33, 23, 13, 12] of Points::c0.
constexpr int kSym[3][3] = {{0, 5, 4}, {5, 1, 3}, {4, 3, 2}};

// Packed index of the shape-function pair k <= l (36 pairs).
constexpr int PairIndex(int k, int l) { return k <= l ? k * 8 - k * (k - 1) / 2 + (l - k) : PairIndex(l, k); }

// The nodal vectors of 24 coordinates as the columns of a 3 x 8 matrix.
Eigen::Map<const Eigen::Matrix<double, 3, 8>> NodalVectors(const double* e) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 8>>(e);
}

// A block of points seen through Eigen.
template <int P>
struct BlockOf {
  explicit BlockOf(const Points<P>& p) : d(p.d), w(p.w), c0(p.c0), count(p.count) {}
  Eigen::Map<const Eigen::Matrix<double, 3 * P, 8>, Eigen::Aligned64> d;
  Eigen::Map<const Eigen::Array<double, P, 1>, Eigen::Aligned64> w;
  Eigen::Map<const Eigen::Array<double, P, 6>, Eigen::Aligned64> c0;
  int count;
};

// Sums over the Gauss points of one evaluation (EvaluateBlocks), turned into f and H once
// (Finish): the enhanced formulation's two laws add into one set.
struct Sums {
  Eigen::Matrix<double, 8, 3> ft;  // force: ft(k, i) = f(3k + i)
  Eigen::Matrix<double, 24, 24> gram_l,
      gram_m;  // lower triangles: Lambda Gamma(g), sigma Gamma(h_u) (isotropic: Gamma(g))
  Eigen::Matrix<double, 24, 24> gram_x,
      gram_mx;                            // damping, full: Lambda sum w G^T Gd, sigma Hd_u^T H_u (isotropic: G^T Gd)
  Eigen::Matrix<double, 36, 6> dd_ff;     // (k <= l, i <= j): sum_g w sum_ab M'_ab D_ak D_al F_ib F_jb
  Eigen::Matrix<double, 36, 9> dd_ffx;    // (k <= l, 3 i + j): the same with (F, Fd)
  Eigen::Matrix<double, 8, 8> geometric;  // sum_g w D S D^T
  double U = 0.0;                         // elastic strain energy [J]
  double min_det = __builtin_inf();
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

template <bool kIsotropic, bool kDamped, int P>
void EvaluateBlocks(const Points<P>* blocks, int num_blocks, const Law& law, const Element& el, const Request& r,
                    Sums& s) {
  // Per block of P points, in structure-of-arrays form (column i, segment a of a 3P x 3 matrix
  // holds F_ia at the P points): F = D X^T with one fixed-size product, the metric, strain and
  // w S by array operations, and the force f^T = D^T (F w S) with one more product.
  // The law S = Lambda tr(E) I + 2 M o E (M symmetric; isotropic: Lambda = lambda, M = mu).
  // Tangent (docs/theory.md §3.3), for coordinates (k, i), (l, j) (node-major 3k + i):
  //   K = Lambda sum_g w g_ik g_jl + sum_ab M_ab sum_g w (h^a_jk h^b_il + D_ak D_al F_ib F_jb)
  //       + delta_ij sum_g w (D S D^T)_kl,
  // with g = F D^T (3 x 8) and h^a_jk = F_ja D_ak. With M = sigma u u^T + diag(d) (BeamElement::MakeLaw) the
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
  const double mu = law.m[0][0];  // the isotropic M
  const double alpha = el.alpha;
  double msym[6];  // M in the order of kSym
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) msym[kSym[a][b]] = law.m[a][b];
  }
  // kDamped: v != nullptr and alpha > 0 (a template flag, so that the elastic kernel carries no
  // damping code).
  constexpr bool damped = kDamped;
  const bool cross = damped && s.cross;  // the d/de of the damping stress
  const bool need_g = kIsotropic || lambda != 0.0;
  const bool need_h = !kIsotropic && law.sigma != 0.0;
  const Eigen::Matrix<double, 8, 3> xt = NodalVectors(r.e).transpose();
  Eigen::Matrix<double, 8, 3> vt;
  if constexpr (damped) vt = NodalVectors(r.v).transpose();
  for (int block = 0; block < num_blocks; ++block) {
    const BlockOf<P> b(blocks[block]);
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
      s.min_det = Min(s.min_det, det.head(b.count).minCoeff());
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
      for (int k = 0; k < kShape; ++k) {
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
      gram_factor(F, law.u[0], law.u[1], law.u[2], G);
      s.gram_m.template selfadjointView<Eigen::Lower>().rankUpdate(G.transpose(), law.sigma);
      if (cross) {
        Gram Gd;
        gram_factor(Fd, law.u[0], law.u[1], law.u[2], Gd);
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
      for (int k = 0; k < kShape; ++k) {
        for (int l = k; l < kShape; ++l) {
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
      // Stacked over a: w sum_b M'_ab F_ib F_jb (and with (F, Fd) for the damping's d/de).
      Eigen::Matrix<double, 3 * P, 6> ff;
      Eigen::Matrix<double, 3 * P, 9> ffx;  // segment a: w sum_b M'_ab F_ib Fd_jb
      for (int a = 0; a < 3; ++a) {
        const double m0 = law.packed[a][0], m1 = law.packed[a][1], m2 = law.packed[a][2];
        for (int i = 0; i < 3; ++i) {
          for (int j = i; j < 3; ++j) {
            ff.col(kSym[i][j]).template segment<P>(a * P) =
                (b.w * (m0 * F[i][0] * F[j][0] + m1 * F[i][1] * F[j][1] + m2 * F[i][2] * F[j][2])).matrix();
          }
        }
        if (cross) {
          for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
              ffx.col(3 * i + j).template segment<P>(a * P) =
                  (b.w * (m0 * F[i][0] * Fd[j][0] + m1 * F[i][1] * Fd[j][1] + m2 * F[i][2] * Fd[j][2])).matrix();
            }
          }
        }
      }
      if (el.straight_blocks) {
        // Row a = 0 for all 36 pairs; rows 1 and 2 only for the pairs of the shape functions
        // with D_ak != 0 there (kAxisRow[k] = a: 2, 6 and 3, 7), 3 pairs each.
        Eigen::Matrix<double, P, 36> dd0;
        for (int k = 0; k < kShape; ++k) {
          for (int l = k; l < kShape; ++l) dd0.col(PairIndex(k, l)) = (Dc(0, k) * Dc(0, l)).matrix();
        }
        constexpr int kRowPairs[2][3][2] = {{{2, 2}, {2, 6}, {6, 6}}, {{3, 3}, {3, 7}, {7, 7}}};
        Eigen::Matrix<double, P, 3> dd12[2];
        for (int a = 1; a < 3; ++a) {
          for (int q = 0; q < 3; ++q) {
            dd12[a - 1].col(q) = (Dc(a, kRowPairs[a - 1][q][0]) * Dc(a, kRowPairs[a - 1][q][1])).matrix();
          }
        }
        const auto add = [&](const auto& f, auto& sum) {
          sum.noalias() += dd0.transpose().lazyProduct(f.template topRows<P>());
          for (int a = 1; a < 3; ++a) {
            const auto rows = dd12[a - 1].transpose().lazyProduct(f.template middleRows<P>(a * P)).eval();
            for (int q = 0; q < 3; ++q)
              sum.row(PairIndex(kRowPairs[a - 1][q][0], kRowPairs[a - 1][q][1])) += rows.row(q);
          }
        };
        add(ff, s.dd_ff);
        if (cross) add(ffx, s.dd_ffx);
      } else {
        Eigen::Matrix<double, 3 * P, 36> dd;  // stacked over a: D_ak D_al
        for (int a = 0; a < 3; ++a) {
          for (int k = 0; k < kShape; ++k) {
            for (int l = k; l < kShape; ++l)
              dd.col(PairIndex(k, l)).template segment<P>(a * P) = (Dc(a, k) * Dc(a, l)).matrix();
          }
        }
        s.dd_ff.noalias() += dd.transpose().lazyProduct(ff);
        if (cross) s.dd_ffx.noalias() += dd.transpose().lazyProduct(ffx);
      }
    }
    Eigen::Matrix<double, 3 * P, 8> sd;  // segment c of column k: sum_a w S_ca D_ak
    for (int k = 0; k < kShape; ++k) {
      for (int c = 0; c < 3; ++c) {
        sd.col(k).template segment<P>(c * P) =
            (sw[kSym[c][0]] * Dc(0, k) + sw[kSym[c][1]] * Dc(1, k) + sw[kSym[c][2]] * Dc(2, k)).matrix();
      }
    }
    s.geometric.noalias() += b.d.transpose().lazyProduct(sd);
  }
}

// The axis law (Lambda, M diagonal) at axis points with the gradients of a straight element
// (Element::straight_axis): column k of D has one nonzero, D_k in row a(k) = kAxisRow[k]. Then
// F_ia = sum over the k of row a of x_ik D_k, S is diagonal (S_aa = Lambda tr E + 2 M_aa E_aa),
// and with g(3k + i) = F_i,a(k) D_k the tangent terms of EvaluateBlocks reduce to
//   sum w (Lambda + 2 M_aa [a(k) = a(l) = a]) g_3k+i g_3l+j                   (into gram_l)
//   geometric(k, l) = sum w S_a D_k D_l where a(k) = a(l) = a,
// and f(3k + i) = w S_a(k) F_i,a(k) D_k: a few hundred operations a point instead of the full
// 3 x 8 products of a block. Elastic only (the damped law goes through the blocks).
constexpr int kAxisP = kAxisBlockPoints;
using AxisArray = Eigen::Array<double, kAxisP, 1>;

// The tangent terms of one block of axis points, from its D, F, w and w S. Not inlined: inlined
// into EvaluateLaws, g++ 12 made the enhanced force + tangent 5 % slower.
__attribute__((noinline)) void AddStraightAxisTangent(const Law& law, const AxisArray (&D)[8],
                                                      const AxisArray (&F)[3][3], const AxisArray& w,
                                                      const AxisArray (&sw)[3], Sums& s) {
  // The coefficient of g g^T within a pair of nodes (both nodes' shape functions have the rows
  // kAxisRow[0..3]): Lambda, plus 2 M_aa where both coordinates belong to row a.
  Eigen::Matrix<double, 12, 12> coefficient;
  for (int l = 0; l < 4; ++l) {
    for (int k = 0; k < 4; ++k) {
      const int a = kAxisRow[k];
      coefficient.template block<3, 3>(3 * k, 3 * l)
          .setConstant(law.lambda + (a == kAxisRow[l] ? 2.0 * law.m[a][a] : 0.0));
    }
  }
  // Gram factor sqrt(w) g at the points (padding has w = 0), stored transposed so that the
  // products run along contiguous columns, and its products for the node pairs Finish reads:
  // (0, 0), (12, 0), (12, 12).
  const AxisArray sqrt_w = w.sqrt();
  Eigen::Matrix<double, 24, kAxisP> gt;
  for (int k = 0; k < kShape; ++k) {
    for (int i = 0; i < 3; ++i) gt.row(3 * k + i) = (sqrt_w * F[i][kAxisRow[k]] * D[k]).matrix().transpose();
  }
  for (int r0 : {0, 12}) {
    for (int c0 = 0; c0 <= r0; c0 += 12) {
      Eigen::Matrix<double, 12, 12> gg;
      gg.noalias() = gt.template middleRows<12>(r0).lazyProduct(gt.template middleRows<12>(c0).transpose());
      s.gram_l.template block<12, 12>(r0, c0) += coefficient.cwiseProduct(gg);
    }
  }
  for (int k = 0; k < kShape; ++k) {
    const AxisArray swd = sw[kAxisRow[k]] * D[k];
    for (int l = 0; l < kShape; ++l) {
      if (kAxisRow[l] == kAxisRow[k]) s.geometric(k, l) += (swd * D[l]).sum();
    }
  }
}

void EvaluateStraightAxis(const Points<kAxisBlockPoints>* blocks, int num_blocks, const Law& law, const Request& r,
                          Sums& s) {
  // The block's points side by side (arrays of P): F, E, S, the force and the tangent terms.
  const Eigen::Map<const Eigen::Matrix<double, 3, 8>> x(r.e);
  const double lambda = law.lambda;
  const double m[3] = {law.m[0][0], law.m[1][1], law.m[2][2]};
  for (int block = 0; block < num_blocks; ++block) {
    const Points<kAxisP>& b = blocks[block];
    AxisArray D[8];  // the one nonzero of column k, row kAxisRow[k], at the points
    for (int k = 0; k < kShape; ++k) D[k] = Eigen::Map<const AxisArray>(b.d + k * 3 * kAxisP + kAxisRow[k] * kAxisP);
    AxisArray F[3][3];
    for (int i = 0; i < 3; ++i) {
      F[i][0] = x(i, 0) * D[0] + x(i, 1) * D[1] + x(i, 4) * D[4] + x(i, 5) * D[5];
      F[i][1] = x(i, 2) * D[2] + x(i, 6) * D[6];
      F[i][2] = x(i, 3) * D[3] + x(i, 7) * D[7];
    }
    const Eigen::Map<const AxisArray> w(b.w);
    AxisArray E[3], S[3], sw[3];
    for (int a = 0; a < 3; ++a) {
      E[a] = 0.5 * (F[0][a] * F[0][a] + F[1][a] * F[1][a] + F[2][a] * F[2][a] -
                    Eigen::Map<const AxisArray>(b.c0 + a * kAxisP));
    }
    const AxisArray ltr = lambda * (E[0] + E[1] + E[2]);
    for (int a = 0; a < 3; ++a) {
      S[a] = ltr + (2.0 * m[a]) * E[a];
      sw[a] = w * S[a];
    }
    if (s.energy) s.U += 0.5 * (sw[0] * E[0] + sw[1] * E[1] + sw[2] * E[2]).sum();
    const AxisArray det = F[0][0] * (F[1][1] * F[2][2] - F[1][2] * F[2][1]) -
                          F[0][1] * (F[1][0] * F[2][2] - F[1][2] * F[2][0]) +
                          F[0][2] * (F[1][0] * F[2][1] - F[1][1] * F[2][0]);
    s.min_det = Min(s.min_det, det.head(b.count).minCoeff());
    if (s.force) {
      for (int k = 0; k < kShape; ++k) {
        const AxisArray c = sw[kAxisRow[k]] * D[k];
        for (int i = 0; i < 3; ++i) s.ft(k, i) += (c * F[i][kAxisRow[k]]).sum();
      }
    }
    if (s.tangent) AddStraightAxisTangent(law, D, F, w, sw, s);
  }
}

template <bool kIsotropic, bool kDamped>
void Finish(const Sums& s, const Element& el, const Request& r) {
  if (r.f) {
    for (int k = 0; k < kShape; ++k) {
      for (int i = 0; i < 3; ++i) r.f[3 * k + i] += s.ft(k, i);
    }
  }
  if (!r.H) return;
  Eigen::Map<Eigen::Matrix<double, 24, 24>> H(r.H);
  const double wK = r.wK, wC = r.wC;
  // Blocks (k, l) with k >= l from the lower triangles; the tangent is symmetric. Entry (i, j)
  // of block (k, l): Gamma_l(3k+i, 3l+j) + Gamma_m(3k+j, 3l+i) (isotropic: lambda and mu
  // times the one Gamma_l) + the packed term + delta_ij geometric(k, l). Scalar loops: as
  // Eigen expressions of 3 x 3 blocks g++ 12 left a per-coefficient call here.
  const double lambda = el.full->lambda, mu = el.full->m[0][0];  // isotropic
  const double alpha = el.alpha;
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
      for (int i = 0; i < 3; ++i) H(3 * k + i, 3 * l + j) += K[j][i];
    }
    if (k == l) return;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) H(3 * l + j, 3 * k + i) += K[j][i];
    }
  };
  for (int l = 0; l < kShape; ++l) {
    // Diagonal blocks of the Gram matrices hold only their lower triangle.
    add_block(
        l, l, [&](int i, int j) { return i >= j ? s.gram_l(3 * l + i, 3 * l + j) : s.gram_l(3 * l + j, 3 * l + i); },
        [&](int i, int j) { return i >= j ? s.gram_m(3 * l + i, 3 * l + j) : s.gram_m(3 * l + j, 3 * l + i); });
    for (int k = l + 1; k < kShape; ++k) {
      add_block(
          k, l, [&](int i, int j) { return s.gram_l(3 * k + i, 3 * l + j); },
          [&](int i, int j) { return s.gram_m(3 * k + i, 3 * l + j); });
    }
  }
  // The damping stress's d/de, every block (not symmetric).
  if (kDamped && s.cross) {
    const double w_x = wK * alpha;
    for (int l = 0; l < kShape; ++l) {
      for (int k = 0; k < kShape; ++k) {
        const int kl = PairIndex(k, l);
        for (int j = 0; j < 3; ++j) {
          for (int i = 0; i < 3; ++i) {
            const double g_terms = kIsotropic
                                       ? lambda * s.gram_x(3 * k + i, 3 * l + j) + mu * s.gram_x(3 * l + i, 3 * k + j)
                                       : s.gram_x(3 * k + i, 3 * l + j) + s.gram_mx(3 * k + j, 3 * l + i);
            H(3 * k + i, 3 * l + j) += w_x * (g_terms + s.dd_ffx(kl, 3 * i + j));
          }
        }
      }
    }
  }
}

template <bool kIsotropic, bool kDamped>
double EvaluateLaws(const Element& el, const Request& r) {
  Sums s(kIsotropic, r.f != nullptr, r.H != nullptr, kDamped && r.H && r.wK != 0.0, r.U != nullptr);
  if constexpr (kIsotropic) {
    EvaluateBlocks<true, kDamped>(el.blocks, el.num_blocks, *el.full, el, r, s);
  } else {
    EvaluateBlocks<false, kDamped>(el.blocks, el.num_blocks, *el.full, el, r, s);
    if (!kDamped && el.straight_axis) {
      EvaluateStraightAxis(el.axis_blocks, el.num_axis_blocks, *el.axis, r, s);
    } else {
      EvaluateBlocks<false, kDamped>(el.axis_blocks, el.num_axis_blocks, *el.axis, el, r, s);
    }
  }
  Finish<kIsotropic, kDamped>(s, el, r);
  if (r.U) *r.U = s.U;
  return s.min_det;
}

}  // namespace

double Evaluate(const Element& el, const Request& r) {
  const bool damped = r.v != nullptr && el.alpha > 0.0;
  if (el.isotropic) return damped ? EvaluateLaws<true, true>(el, r) : EvaluateLaws<true, false>(el, r);
  return damped ? EvaluateLaws<false, true>(el, r) : EvaluateLaws<false, false>(el, r);
}

}  // namespace ancf::kernel::ANCFDAE_KERNEL_NAMESPACE
