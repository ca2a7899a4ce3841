// Dense-block LU of a KKT matrix whose unknowns come in groups of consecutive columns with the
// same pattern (a beam node's 12 coordinates, a body's coordinates, a joint's multipliers):
// each group is one dense block, the block graph is ordered once (AMD on the coordinate blocks,
// each multiplier block right after the last coordinate block it touches) and factorized with
// dense kernels (the diagonal blocks inverted with partial pivoting inside each, no pivoting
// across blocks; compiled per instruction set, block_lu_kernels.hpp) (docs/theory.md §6.4). That order is stable when
// the coordinate block is positive definite or near it (the generalized-alpha iteration matrix, the mass plus O(h)
// terms), not in general: Factor() reports failure when a pivot is zero or the multipliers grow past kMaxMultiplier,
// and the caller then uses a pivoting sparse LU (KktSystem falls back to KLU).
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/linalg/block_lu_kernels.hpp"
#include "engine/linalg/pattern.hpp"

namespace ancf {

class BlockLu {
 public:
  // Largest multiplier accepted, relative to the row scales r (the largest |entry| of each row):
  // |L_il| r_l <= kMaxMultiplier r_i, the bound on the row-scaled matrix, whatever the rows'
  // units. A pivoting LU keeps these at most 1 / (its pivot tolerance) (KLU: 1e3). A near-singular
  // diagonal block (whose pivot a pivoting LU would take from another block) gives 1/eps; the
  // iteration matrices measured give 10 to 200 (beam pendulums), 2.5e3 (spin_up) and 5e6 (the
  // slider-crank: the crank's mass block in natural coordinates is that ill-conditioned).
  // 1e8 bounds the relative error of a solve near 1e-8, which Newton's iteration corrects.
  static constexpr double kMaxMultiplier = 1e8;
  // Mean block size below which usable() is false: blocks of a few unknowns (scalar joint rows,
  // a pattern without node structure) are KLU's ground, where the dense kernels' per-block work
  // does not pay (a choice: the models here have means of 9.7, the slider-crank, to 12).
  static constexpr double kMinMeanBlock = 4.0;

  // pattern: square and structurally symmetric; its last num_multipliers unknowns have no
  // diagonal entries (a KKT system's multipliers) and must be eliminated after the coordinates
  // they couple to. The pattern's indices are not kept. isa: the index into isa::Built() of the
  // numerical copy to use (this process's by default).
  BlockLu(const CscPattern& pattern, Index num_multipliers);
  BlockLu(const CscPattern& pattern, Index num_multipliers, std::size_t isa);
  BlockLu(const BlockLu&) = delete;
  BlockLu& operator=(const BlockLu&) = delete;

  // Whether the blocks are large enough to use (see kMinMeanBlock).
  bool usable() const { return usable_; }
  Index num_blocks() const { return static_cast<Index>(size_.size()); }  // 0 when not usable
  // Whether the factorization works in the values themselves: every entry of every dense block
  // of the factors (diagonal, L and U blocks, Schur targets) is in the pattern, and each block's
  // columns are equally spaced in the values (a node-structured pattern: a node's columns have the
  // same rows). Otherwise the values are copied into the factors' own layout first.
  bool in_place() const { return in_place_; }
  // The entries (row, column) the dense blocks hold that the pattern lacks (structural zeros of
  // the blocks and fill), sorted by column; empty when in_place(). A pattern with these added
  // (as explicit zeros) may factorize in place.
  const std::vector<std::pair<Index, Index>>& missing() const { return missing_; }

  // Lays the same blocks (and elimination order) out on pattern, which holds the pattern analysed
  // and possibly more entries (missing() added as explicit zeros): then in place if it holds every
  // block. Values are then in this pattern's order.
  void Relayout(const CscPattern& pattern);

  // Numerical factorization of values (pattern order); false when a pivot is zero or not finite
  // or a multiplier exceeds kMaxMultiplier, or values is not of the pattern's size (nothing is
  // allocated either way). When in_place(),
  // the factors overwrite values, succeeded or not, and Solve reads them there: values must then
  // stay as they are, and alive, until the last Solve.
  bool Factor(std::span<double> values);
  // rhs <- A^-1 rhs with the last successful factorization.
  void Solve(Eigen::Ref<Eigen::VectorXd> rhs) const;

 private:
  // Pattern entries from ... from + length - 1 (rows row ... row + length - 1 of one column), to
  // data_[to ...] (to unused when in place).
  struct Run {
    Index from;
    Index to;
    Index length;
    Index row;
  };

  bool usable_ = false;
  bool in_place_ = false;
  Index n_ = 0;
  Index nnz_ = 0;  // of the pattern laid out
  // Per elimination step k: its block's first unknown and size, the later blocks its L column
  // and U row touch (as steps, ascending), and where its blocks are (block_lu::Plan).
  std::vector<Index> first_, size_;
  std::vector<Index> struct_begin_;  // into struct_ (steps + 1 offsets)
  std::vector<Index> struct_;        // the later steps
  std::vector<Index> unknown_step_;  // the step of each unknown
  std::vector<block_lu::Block> diag_, lower_, upper_;
  // Schur targets of step k: pairs (a, b) of its struct_ entries, row-major, from target_begin_.
  std::vector<Index> target_begin_;
  std::vector<block_lu::Block> targets_;
  std::vector<std::pair<Index, Index>> missing_;
  std::vector<Run> runs_;
  std::vector<Run> zeros_;           // slots of data_ no run writes (from and row unused)
  std::vector<double> row_scale_;    // max |entry| of each row of the last matrix
  std::vector<double> data_;         // the factors, unless in place
  const double* factors_ = nullptr;  // data_ or the values of the last factorization
  block_lu::Plan plan_{};            // the arrays above, for the numerical copy
  const block_lu::Copy* copy_;       // of this process's instruction set
};

}  // namespace ancf
