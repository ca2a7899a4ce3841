// Compressed sparse column patterns with 64-bit indices (SUNDIALS' sunindextype here), built
// once; values live in separate arrays in the same order. A BlockSystem places several patterns
// (optionally transposed) into one larger system and maps each block's entries to their slots,
// so an analysis scatters assembled block values without any search.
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

 private:
  CscPattern pattern_;
  std::vector<std::vector<Index>> slots_;
};

}  // namespace ancf
