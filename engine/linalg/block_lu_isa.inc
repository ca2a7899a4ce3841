// The dense-block LU's numerical part (block_lu_kernels.hpp), included by block_lu_<isa>.cpp
// after defining ANCFDAE_BLOCK_LU_NAMESPACE (the copy's namespace) and the macro Eigen (Eigen's
// namespace name in this copy, as the element kernel's copy of the same instruction set), with
// no Eigen header included before. Only Eigen and builtins here: a std template instantiated in
// a copy would be a weak symbol the linker could share between copies (the test kernel_symbols
// checks the objects).
//
// The factors are kept as A = L D U with unit block triangles: per step k the inverse of its
// Schur-complemented diagonal block D_k^-1, the multipliers L_jk = A_jk D_k^-1 (its L blocks) and
// the rows A_kj as they are (its U blocks; U_kj = D_k^-1 A_kj is never formed). The Schur update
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

// The multiplier bound on the L block of later step a of step k (rows x size, leading dimension
// ld): |l_il| r_l <= bound r_i with the row scales r (false for a NaN).
bool Bounded(const Plan& plan, Int k, Int a, const double* l, Int ld, const double* row_scale) {
  const Int b = plan.size[k];
  const double* rows = row_scale + plan.first[plan.later[a]];
  const Int bi = plan.size[plan.later[a]];
  bool ok = true;
  for (Int c = 0; c < b; ++c) {
    const double* lc = l + c * ld;
    const double column = row_scale[plan.first[k] + c];
    for (Int i = 0; i < bi; ++i) ok &= __builtin_fabs(lc[i]) * column <= plan.max_multiplier * rows[i];
  }
  return ok;
}

// Storage of at most kMaxBlock rows and columns on the stack (no allocation).
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxBlock, kMaxBlock>;
using Strided = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstStrided = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using NodeStrided = Eigen::Map<NodeMatrix, 0, Eigen::OuterStride<>>;

// Block b of data as a rows x cols matrix.
Strided At(double* data, const Block& b, Int rows, Int cols) {
  return Strided(data + b.offset, rows, cols, Eigen::OuterStride<>(b.ld));
}
using ConstNodeStrided = Eigen::Map<const NodeMatrix, 0, Eigen::OuterStride<>>;

// a <- a^-1 for a b x b block (column-major, leading dimension ld, b <= kMaxBlock; kB = b at
// compile time, or Eigen::Dynamic), by Gauss-Jordan elimination with partial pivoting on its
// transpose, which is a read row-major: its rows are contiguous, so that the row swaps,
// scalings and rank-one updates vectorize. False for a zero or non-finite pivot.
template <int kB>
bool InvertBlock(double* a, Int ld, Int b) {
  constexpr int kMax = kB == Eigen::Dynamic ? static_cast<int>(kMaxBlock) : kB;
  Eigen::Map<Eigen::Matrix<double, kB, kB, Eigen::RowMajor>, 0, Eigen::OuterStride<>> m(a, b, b,
                                                                                        Eigen::OuterStride<>(ld));
  int pivot[kMax];
  for (Int k = 0; k < b; ++k) {
    Eigen::Index p = 0;
    const double big = m.col(k).tail(b - k).cwiseAbs().maxCoeff(&p);
    if (!(big > 0.0) || !__builtin_isfinite(big)) return false;
    p += k;
    pivot[k] = static_cast<int>(p);
    if (p != k) m.row(k).swap(m.row(p));
    Eigen::Matrix<double, kB, 1, 0, kMax, 1> c = m.col(k);
    const double inverse = 1.0 / c(k);
    c(k) = 0.0;
    m.col(k).setZero();
    m(k, k) = 1.0;
    m.row(k) *= inverse;
    const Eigen::Matrix<double, 1, kB, Eigen::RowMajor, 1, kMax> row = m.row(k);
    m.noalias() -= c * row;
  }
  for (Int k = b - 1; k >= 0; --k) {
    if (pivot[k] != k) m.col(k).swap(m.col(pivot[k]));
  }
  return m.allFinite();
}

// Step k for any sizes: D_k^-1, then per later step L_jk = A_jk D_k^-1 (bounded), then the
// Schur updates A_ij -= L_ik A_kj of every pair. When the later steps' rows add up to at most
// kMaxBlock, their L and U blocks are gathered into two panels on the stack, so that the
// multipliers and the updates are one product each (the blocks of a body's or a joint's step
// are small: products of them one by one cost more than the gathering).
bool FactorStep(const Plan& plan, Int k, double* data, const double* row_scale) {
  const Int b = plan.size[k];
  const Block& d = plan.diag[k];
  double* diag = data + d.offset;
  if (!(b == kNodeBlock ? InvertBlock<kNodeBlock>(diag, d.ld, b) : InvertBlock<Eigen::Dynamic>(diag, d.ld, b)))
    return false;
  const ConstStrided inverse(diag, b, b, Eigen::OuterStride<>(d.ld));
  const Int begin = plan.struct_begin[k], end = plan.struct_begin[k + 1];
  const Block* target = plan.targets + plan.target_begin[k];
  Int h = 0;
  for (Int a = begin; a < end; ++a) h += plan.size[plan.later[a]];
  if (h <= kMaxBlock) {
    SmallMatrix lower(h, b), upper(b, h);
    for (Int a = begin, row = 0; a < end; row += plan.size[plan.later[a]], ++a) {
      const Int bi = plan.size[plan.later[a]];
      lower.middleRows(row, bi) = At(data, plan.lower[a], bi, b);
      upper.middleCols(row, bi) = At(data, plan.upper[a], b, bi);
    }
    const SmallMatrix multipliers = lower.lazyProduct(inverse);
    for (Int a = begin, row = 0; a < end; row += plan.size[plan.later[a]], ++a) {
      const Int bi = plan.size[plan.later[a]];
      Strided l = At(data, plan.lower[a], bi, b);
      l = multipliers.middleRows(row, bi);
      if (!Bounded(plan, k, a, l.data(), plan.lower[a].ld, row_scale)) return false;
    }
    const SmallMatrix update = multipliers.lazyProduct(upper);
    for (Int a = begin, row = 0; a < end; row += plan.size[plan.later[a]], ++a) {
      const Int bi = plan.size[plan.later[a]];
      for (Int c = begin, col = 0; c < end; col += plan.size[plan.later[c]], ++c, ++target) {
        const Int bj = plan.size[plan.later[c]];
        At(data, *target, bi, bj) -= update.block(row, col, bi, bj);
      }
    }
    return true;
  }
  for (Int a = begin; a < end; ++a) {
    const Block& l = plan.lower[a];
    Strided lower = At(data, l, plan.size[plan.later[a]], b);
    const SmallMatrix product = lower.lazyProduct(inverse);
    lower = product;
    if (!Bounded(plan, k, a, lower.data(), l.ld, row_scale)) return false;
  }
  for (Int a = begin; a < end; ++a) {
    const Int bi = plan.size[plan.later[a]];
    const Strided li = At(data, plan.lower[a], bi, b);
    for (Int c = begin; c < end; ++c, ++target) {
      const Int bj = plan.size[plan.later[c]];
      const Strided uc = At(data, plan.upper[c], b, bj);
      const SmallMatrix update = li.lazyProduct(uc);
      At(data, *target, bi, bj) -= update;
    }
  }
  return true;
}

// Step k of a node inside a chain: a node block with one later node block, every size fixed.
bool FactorNodeStep(const Plan& plan, Int k, double* data, const double* row_scale) {
  const Block& d = plan.diag[k];
  if (!InvertBlock<kNodeBlock>(data + d.offset, d.ld, kNodeBlock)) return false;
  const ConstNodeStrided inverse(data + d.offset, Eigen::OuterStride<>(d.ld));
  const Int a = plan.struct_begin[k];
  const Block& l = plan.lower[a];
  NodeStrided lower(data + l.offset, Eigen::OuterStride<>(l.ld));
  const NodeMatrix multipliers = lower.lazyProduct(inverse);
  if (!Bounded(plan, k, a, multipliers.data(), kNodeBlock, row_scale)) return false;
  lower = multipliers;
  const Block& target = plan.targets[plan.target_begin[k]];
  const Block& u = plan.upper[a];
  const NodeMatrix update = multipliers.lazyProduct(ConstNodeStrided(data + u.offset, Eigen::OuterStride<>(u.ld)));
  NodeStrided(data + target.offset, Eigen::OuterStride<>(target.ld)) -= update;
  return true;
}

}  // namespace

bool Factor(const Plan& plan, double* data, const double* row_scale) {
  for (Int k = 0; k < plan.steps; ++k) {
    const Int a = plan.struct_begin[k];
    const bool node =
        plan.size[k] == kNodeBlock && plan.struct_begin[k + 1] - a == 1 && plan.size[plan.later[a]] == kNodeBlock;
    if (!(node ? FactorNodeStep(plan, k, data, row_scale) : FactorStep(plan, k, data, row_scale))) return false;
  }
  return true;
}

// v -= a u for an m x n block a (leading dimension ld): fixed-size (and inlined) for node blocks.
void SubtractProduct(const double* a, Int ld, const double* u, double* v, Int m, Int n) {
  if (m == kNodeBlock && n == kNodeBlock) {
    Eigen::Map<NodeVector>(v) -=
        ConstNodeStrided(a, Eigen::OuterStride<>(ld)).lazyProduct(Eigen::Map<const NodeVector>(u));
  } else {
    AddProduct(-1.0, a, ld, u, n, v, 0, m, n, 1);
  }
}

void Solve(const Plan& plan, const double* data, double* x) {
  // L w = b: w_j -= L_jk w_k, block column by block column.
  for (Int k = 0; k < plan.steps; ++k) {
    const Int b = plan.size[k];
    const double* xk = x + plan.first[k];
    for (Int a = plan.struct_begin[k]; a < plan.struct_begin[k + 1]; ++a) {
      const Int j = plan.later[a];
      SubtractProduct(data + plan.lower[a].offset, plan.lower[a].ld, xk, x + plan.first[j], plan.size[j], b);
    }
  }
  // D U x = w, backwards: x_k = D_k^-1 (w_k - sum_j A_kj x_j).
  for (Int k = plan.steps - 1; k >= 0; --k) {
    const Int b = plan.size[k];
    double* xk = x + plan.first[k];
    for (Int a = plan.struct_begin[k]; a < plan.struct_begin[k + 1]; ++a) {
      const Int j = plan.later[a];
      SubtractProduct(data + plan.upper[a].offset, plan.upper[a].ld, x + plan.first[j], xk, b, plan.size[j]);
    }
    const Block& d = plan.diag[k];
    if (b == kNodeBlock) {
      Eigen::Map<NodeVector> v(xk);
      const NodeVector t = v;
      v = ConstNodeStrided(data + d.offset, Eigen::OuterStride<>(d.ld)).lazyProduct(t);
    } else {
      double t[kMaxBlock];
      for (Int i = 0; i < b; ++i) {
        t[i] = xk[i];
        xk[i] = 0.0;
      }
      AddProduct(1.0, data + d.offset, d.ld, t, b, xk, 0, b, b, 1);
    }
  }
}

}  // namespace ancf::block_lu::ANCFDAE_BLOCK_LU_NAMESPACE
