// The dense-block LU's numerical part (block_lu_kernels.hpp), included by block_lu_<isa>.cpp
// after defining ANCFDAE_BLOCK_LU_NAMESPACE (the copy's namespace) and the macro Eigen (Eigen's
// namespace name in this copy, as the element kernel's copy of the same instruction set), with
// no Eigen header included before. Only Eigen and builtins here: a std template instantiated in
// a copy would be a weak symbol the linker could share between copies (the test kernel_symbols
// checks the objects).
//
// The factors are kept as A = L D U with unit block triangles: per step k the inverse of its
// Schur-complemented diagonal block D_k^-1, the multipliers L_jk = A_jk D_k^-1 (the L panel) and
// the rows A_kj as they are (the U panel; U_kj = D_k^-1 A_kj is never formed). The Schur update
// is A_ij -= L_ik A_kj. Inverting the diagonal blocks costs a third more operations than
// triangular solves with them, but then nearly all of them are products of small dense
// matrices, which vectorize, where the triangular solves' short dependent loops did not
// (bench_scaling's AlphaMatrix, 1024 elements: 1.32 us per element with triangular solves,
// 0.73 us so).
#ifndef ANCFDAE_BLOCK_LU_NAMESPACE
#error "define ANCFDAE_BLOCK_LU_NAMESPACE before including block_lu_isa.inc"
#endif

#include <Eigen/Core>

#include "engine/linalg/block_lu_kernels.hpp"

namespace ancf::block_lu::ANCFDAE_BLOCK_LU_NAMESPACE {
namespace {

// The block size the fixed-size path is compiled for: a beam node's (and a rigid body's)
// coordinates.
constexpr int kNodeBlock = 12;
using NodeMatrix = Eigen::Matrix<double, kNodeBlock, kNodeBlock>;
using NodeVector = Eigen::Matrix<double, kNodeBlock, 1>;

inline Int MinInt(Int a, Int b) { return b < a ? b : a; }

// a (b x b, column-major) <- a^-1 by an LU with partial pivoting; false for a zero or
// non-finite pivot. work: b * b doubles.
bool Invert(double* a, Int b, double* work) {
  int pivot[kMaxBlock];
  for (Int k = 0; k < b; ++k) {
    double* col = a + k * b;
    Int p = k;
    double big = __builtin_fabs(col[k]);
    for (Int i = k + 1; i < b; ++i) {
      if (__builtin_fabs(col[i]) > big) {
        big = __builtin_fabs(col[i]);
        p = i;
      }
    }
    if (!(big > 0.0) || !__builtin_isfinite(big)) return false;
    pivot[k] = static_cast<int>(p);
    if (p != k) {
      for (Int j = 0; j < b; ++j) {
        const double t = a[k + j * b];
        a[k + j * b] = a[p + j * b];
        a[p + j * b] = t;
      }
    }
    const double inverse = 1.0 / col[k];
    for (Int i = k + 1; i < b; ++i) col[i] *= inverse;
    for (Int j = k + 1; j < b; ++j) {
      double* cj = a + j * b;
      const double ukj = cj[k];
      for (Int i = k + 1; i < b; ++i) cj[i] -= col[i] * ukj;
    }
  }
  // work <- P (the identity with the pivots' row swaps), then L^-1 and U^-1 column by column.
  for (Int i = 0; i < b * b; ++i) work[i] = 0.0;
  Int row_of[kMaxBlock];
  for (Int i = 0; i < b; ++i) row_of[i] = i;
  for (Int i = 0; i < b; ++i) {
    const Int t = row_of[i];
    row_of[i] = row_of[pivot[i]];
    row_of[pivot[i]] = t;
  }
  for (Int i = 0; i < b; ++i) work[i + row_of[i] * b] = 1.0;
  for (Int j = 0; j < b; ++j) {
    double* x = work + j * b;
    for (Int k = 0; k < b; ++k) {
      const double xk = x[k];
      for (Int i = k + 1; i < b; ++i) x[i] -= a[i + k * b] * xk;
    }
    for (Int k = b - 1; k >= 0; --k) {
      x[k] /= a[k + k * b];
      const double xk = x[k];
      for (Int i = 0; i < k; ++i) x[i] -= a[i + k * b] * xk;
    }
  }
  bool finite = true;
  for (Int i = 0; i < b * b; ++i) {
    a[i] = work[i];
    finite &= __builtin_isfinite(work[i]);
  }
  return finite;
}

// t (rows x cols, leading dimension ldt) += s l (rows x depth, ldl) u (depth x cols, ldu).
void AddProduct(double s, const double* l, Int ldl, const double* u, Int ldu, double* t, Int ldt, Int rows, Int depth,
                Int cols) {
  for (Int j = 0; j < cols; ++j) {
    double* tj = t + j * ldt;
    const double* uj = u + j * ldu;
    for (Int k = 0; k < depth; ++k) {
      const double ukj = s * uj[k];
      const double* lk = l + k * ldl;
      for (Int i = 0; i < rows; ++i) tj[i] += lk[i] * ukj;
    }
  }
}

// The multiplier bound on step k's L panel l (height x size, column-major): |l_il| r_l <=
// bound r_i with the row scales r (false for a NaN).
bool Bounded(const Plan& plan, Int k, const double* l, const double* row_scale) {
  const Int b = plan.size[k], h = plan.height[k];
  bool ok = true;
  for (Int a = plan.struct_begin[k]; a < plan.struct_begin[k + 1]; ++a) {
    const double* rows = row_scale + plan.first[plan.later[a]];
    const Int bi = plan.size[plan.later[a]];
    for (Int c = 0; c < b; ++c) {
      const double* lc = l + plan.offset[a] + c * h;
      const double column = row_scale[plan.first[k] + c];
      for (Int i = 0; i < bi; ++i) ok &= __builtin_fabs(lc[i]) * column <= plan.max_multiplier * rows[i];
    }
  }
  return ok;
}

// Step k for any sizes.
bool FactorStep(const Plan& plan, Int k, double* data, const double* row_scale) {
  const Int b = plan.size[k], h = plan.height[k];
  double work[kMaxBlock * kMaxBlock];
  double* diag = data + plan.diag[k];
  if (!Invert(diag, b, work)) return false;
  if (h == 0) return true;
  double* lower = data + plan.lower[k];
  const double* upper = data + plan.upper[k];
  // L panel <- A_jk D_k^-1, kMaxBlock rows at a time through work.
  for (Int r0 = 0; r0 < h; r0 += kMaxBlock) {
    const Int rows = MinInt(kMaxBlock, h - r0);
    for (Int i = 0; i < rows * b; ++i) work[i] = 0.0;
    AddProduct(1.0, lower + r0, h, diag, b, work, rows, rows, b, b);
    for (Int j = 0; j < b; ++j) {
      for (Int i = 0; i < rows; ++i) lower[r0 + i + j * h] = work[i + j * rows];
    }
  }
  if (!Bounded(plan, k, lower, row_scale)) return false;
  // Schur updates A_ij -= L_ik A_kj.
  const Target* target = plan.targets + plan.target_begin[k];
  for (Int a = plan.struct_begin[k]; a < plan.struct_begin[k + 1]; ++a) {
    const Int bi = plan.size[plan.later[a]];
    for (Int c = plan.struct_begin[k]; c < plan.struct_begin[k + 1]; ++c, ++target) {
      AddProduct(-1.0, lower + plan.offset[a], h, upper + plan.offset[c] * b, b, data + target->offset, target->ld, bi,
                 b, plan.size[plan.later[c]]);
    }
  }
  return true;
}

// a <- a^-1 for a node block (column-major), by Gauss-Jordan elimination with partial pivoting
// on its transpose, which is a read row-major: its rows are contiguous, so that the row swaps,
// scalings and rank-one updates vectorize. False for a zero or non-finite pivot.
bool InvertNode(double* a) {
  Eigen::Map<Eigen::Matrix<double, kNodeBlock, kNodeBlock, Eigen::RowMajor>> m(a);
  int pivot[kNodeBlock];
  for (int k = 0; k < kNodeBlock; ++k) {
    Eigen::Index p = 0;
    const double big = m.col(k).tail(kNodeBlock - k).cwiseAbs().maxCoeff(&p);
    if (!(big > 0.0) || !__builtin_isfinite(big)) return false;
    p += k;
    pivot[k] = static_cast<int>(p);
    if (p != k) m.row(k).swap(m.row(p));
    NodeVector c = m.col(k);
    const double inverse = 1.0 / c(k);
    c(k) = 0.0;
    m.col(k).setZero();
    m(k, k) = 1.0;
    m.row(k) *= inverse;
    const Eigen::Matrix<double, 1, kNodeBlock> row = m.row(k);
    m.noalias() -= c * row;
  }
  for (int k = kNodeBlock - 1; k >= 0; --k) {
    if (pivot[k] != k) m.col(k).swap(m.col(pivot[k]));
  }
  return m.allFinite();
}

// Step k of a node inside a chain: a node block with one later node block, every size fixed.
bool FactorNodeStep(const Plan& plan, Int k, double* data, const double* row_scale) {
  double* diag = data + plan.diag[k];
  if (!InvertNode(diag)) return false;
  const Eigen::Map<const NodeMatrix> inverse(diag);
  Eigen::Map<NodeMatrix> lower(data + plan.lower[k]);
  const NodeMatrix multipliers = lower.lazyProduct(inverse);
  // The multiplier bound, |l_il| r_l <= bound r_i.
  const Eigen::Map<const NodeVector> rows(row_scale + plan.first[plan.later[plan.struct_begin[k]]]);
  const Eigen::Map<const NodeVector> columns(row_scale + plan.first[k]);
  if (!((multipliers.cwiseAbs() * columns.asDiagonal()).array() <=
        (plan.max_multiplier * rows).array().replicate<1, kNodeBlock>())
           .all()) {
    return false;  // also for a NaN
  }
  lower = multipliers;
  const Target& target = plan.targets[plan.target_begin[k]];
  Eigen::Map<NodeMatrix, 0, Eigen::OuterStride<>> t(data + target.offset, Eigen::OuterStride<>(target.ld));
  const NodeMatrix update = multipliers.lazyProduct(Eigen::Map<const NodeMatrix>(data + plan.upper[k]));
  t -= update;
  return true;
}

}  // namespace

bool Factor(const Plan& plan, double* data, const double* row_scale) {
  for (Int k = 0; k < plan.steps; ++k) {
    const bool node = plan.size[k] == kNodeBlock && plan.height[k] == kNodeBlock &&
                      plan.struct_begin[k + 1] - plan.struct_begin[k] == 1;
    if (!(node ? FactorNodeStep(plan, k, data, row_scale) : FactorStep(plan, k, data, row_scale))) return false;
  }
  return true;
}

void Solve(const Plan& plan, const double* data, double* x) {
  // L w = b: w_j -= L_jk w_k, block column by block column.
  for (Int k = 0; k < plan.steps; ++k) {
    const Int b = plan.size[k], h = plan.height[k];
    const double* xk = x + plan.first[k];
    for (Int a = plan.struct_begin[k]; a < plan.struct_begin[k + 1]; ++a) {
      const Int j = plan.later[a];
      AddProduct(-1.0, data + plan.lower[k] + plan.offset[a], h, xk, b, x + plan.first[j], 0, plan.size[j], b, 1);
    }
  }
  // D U x = w, backwards: x_k = D_k^-1 (w_k - sum_j A_kj x_j).
  for (Int k = plan.steps - 1; k >= 0; --k) {
    const Int b = plan.size[k];
    double* xk = x + plan.first[k];
    for (Int a = plan.struct_begin[k]; a < plan.struct_begin[k + 1]; ++a) {
      const Int j = plan.later[a];
      AddProduct(-1.0, data + plan.upper[k] + plan.offset[a] * b, b, x + plan.first[j], plan.size[j], xk, 0, b,
                 plan.size[j], 1);
    }
    if (b == kNodeBlock) {
      Eigen::Map<NodeVector> v(xk);
      const NodeVector t = v;
      v.noalias() = Eigen::Map<const NodeMatrix>(data + plan.diag[k]) * t;
    } else {
      double t[kMaxBlock];
      for (Int i = 0; i < b; ++i) {
        t[i] = xk[i];
        xk[i] = 0.0;
      }
      AddProduct(1.0, data + plan.diag[k], b, t, b, xk, 0, b, b, 1);
    }
  }
}

}  // namespace ancf::block_lu::ANCFDAE_BLOCK_LU_NAMESPACE
