// Compressed sparse column patterns with 64-bit indices (SUNDIALS' sunindextype here), built
// once; values live in separate arrays in the same order. A BlockSystem places several patterns
// (optionally transposed) into one larger system and maps each block's entries to their slots,
// so an analysis scatters assembled block values without any search. The map is kept as runs of
// consecutive entries that land in consecutive slots (a block column placed untransposed is one
// run per column), so a scatter streams values without a per-entry index.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/SparseCore>

namespace ancf {

using Index = std::int64_t;
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, Index>;

struct CscPattern {
  Index rows = 0;
  Index cols = 0;
  std::vector<Index> colptr;  // cols + 1 offsets into rowind
  std::vector<Index> rowind;  // row indices, sorted within each column

  Index nnz() const { return static_cast<Index>(rowind.size()); }
  // Slot of (row, col), or -1 when the entry is not in the pattern (binary search).
  Index Find(Index row, Index col) const;
};

// Pattern of rows x cols holding every (row, col) given (duplicates allowed).
CscPattern MakePattern(Index rows, Index cols, std::vector<std::pair<Index, Index>> entries);
// The n x n identity pattern.
CscPattern IdentityPattern(Index n);

// A read-only Eigen view of pattern + values (no copy).
Eigen::Map<const SparseMatrix> View(const CscPattern& pattern, std::span<const double> values);

// The values of a system seen in the entry order of one of its blocks: entry k of block column c
// is values[k + shift[c]]. An empty shift: the values are in the block's own order. Lets an
// assembly add straight into a system's values, without an intermediate array and a scatter.
struct BlockValues {
  std::span<double> values;
  std::span<const Index> shift;  // per block column, or empty

  BlockValues(std::span<double> v, std::span<const Index> s = {}) : values(v), shift(s) {}
  BlockValues(std::vector<double>& v) : values(v) {}  // NOLINT: a block's own values
  double* column(Index col) const { return values.data() + (shift.empty() ? 0 : shift[static_cast<std::size_t>(col)]); }
};

// One square system assembled from placed blocks.
class BlockSystem {
 public:
  struct Placement {
    const CscPattern* pattern;
    Index row_offset;
    Index col_offset;
    bool transposed;  // place the transpose of pattern
  };

  // size x size system; each placement puts entry (r, c) of its pattern at
  // (row_offset + r, col_offset + c), or at (row_offset + c, col_offset + r) when transposed.
  BlockSystem(Index size, const std::vector<Placement>& blocks);

  const CscPattern& pattern() const { return pattern_; }
  // values[slot(block, k)] += w * block_values[k] for every entry k of the block.
  void Scatter(int block, double w, std::span<const double> block_values, std::span<double> values) const;
  // values[slot(block, k)] = w * block_values[k]: for slots no other block writes, which then
  // need no zeroing first.
  void Assign(int block, double w, std::span<const double> block_values, std::span<double> values) const;
  // values[slot(block, k)] = 0 for every entry k of the block.
  void Zero(int block, std::span<double> values) const;
  // Number of runs of block (entries k ... k + len - 1 to slots s ... s + len - 1).
  std::size_t runs(int block) const { return runs_[static_cast<std::size_t>(block)].size(); }
  // The system values in the entry order of block, which must be untransposed with each column
  // landing in consecutive slots (std::logic_error otherwise; a block no other block overlaps
  // always qualifies).
  BlockValues Placed(int block, std::span<double> values) const;

 private:
  struct Run {
    Index entry;  // first entry of the block
    Index slot;   // its slot in the system
    Index length;
  };
  CscPattern pattern_;
  std::vector<std::vector<Run>> runs_;
  std::vector<std::vector<Index>> shifts_;  // per block column, empty unless Placed() applies
};

}  // namespace ancf
