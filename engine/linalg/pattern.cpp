// CSC pattern construction and block placement.
#include "engine/linalg/pattern.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ancf {

Index CscPattern::Find(Index row, Index col) const {
  if (col < 0 || col >= cols) return -1;
  const auto begin = rowind.begin() + colptr[col], end = rowind.begin() + colptr[col + 1];
  const auto it = std::lower_bound(begin, end, row);
  return (it != end && *it == row) ? static_cast<Index>(it - rowind.begin()) : -1;
}

CscPattern MakePattern(Index rows, Index cols, std::vector<std::pair<Index, Index>> entries) {
  // Bucket the rows by column (a counting sort), then sort and deduplicate each column's short
  // list: O(entries) plus small sorts, instead of one sort of all (row, column) pairs.
  std::vector<Index> start(static_cast<std::size_t>(cols + 1), 0);
  for (const auto& [r, c] : entries) {
    if (r < 0 || r >= rows || c < 0 || c >= cols) throw std::out_of_range("sparse pattern entry out of range");
    ++start[static_cast<std::size_t>(c + 1)];
  }
  for (Index c = 0; c < cols; ++c) start[static_cast<std::size_t>(c + 1)] += start[static_cast<std::size_t>(c)];
  std::vector<Index> bucket(entries.size());
  {
    std::vector<Index> next(start.begin(), start.end() - 1);
    for (const auto& [r, c] : entries) bucket[static_cast<std::size_t>(next[static_cast<std::size_t>(c)]++)] = r;
  }
  CscPattern p;
  p.rows = rows;
  p.cols = cols;
  p.colptr.assign(static_cast<std::size_t>(cols + 1), 0);
  p.rowind.reserve(entries.size());
  for (Index c = 0; c < cols; ++c) {
    const auto begin = bucket.begin() + start[static_cast<std::size_t>(c)];
    const auto end = bucket.begin() + start[static_cast<std::size_t>(c + 1)];
    std::sort(begin, end);
    p.rowind.insert(p.rowind.end(), begin, std::unique(begin, end));
    p.colptr[static_cast<std::size_t>(c + 1)] = static_cast<Index>(p.rowind.size());
  }
  return p;
}

CscPattern IdentityPattern(Index n) {
  CscPattern p;
  p.rows = p.cols = n;
  p.colptr.resize(static_cast<std::size_t>(n + 1));
  p.rowind.resize(static_cast<std::size_t>(n));
  for (Index i = 0; i <= n; ++i) p.colptr[i] = i;
  for (Index i = 0; i < n; ++i) p.rowind[i] = i;
  return p;
}

Eigen::Map<const SparseMatrix> View(const CscPattern& pattern, std::span<const double> values) {
  return Eigen::Map<const SparseMatrix>(pattern.rows, pattern.cols, pattern.nnz(), pattern.colptr.data(),
                                        pattern.rowind.data(), values.data());
}

BlockSystem::BlockSystem(Index size, const std::vector<Placement>& blocks) {
  // Each block entry k at its placed (row, col).
  auto placed = [](const Placement& b, Index r, Index c) {
    return b.transposed ? std::pair<Index, Index>{b.row_offset + c, b.col_offset + r}
                        : std::pair<Index, Index>{b.row_offset + r, b.col_offset + c};
  };
  std::vector<std::pair<Index, Index>> entries;
  {
    std::size_t count = 0;
    for (const Placement& b : blocks) count += static_cast<std::size_t>(b.pattern->nnz());
    entries.reserve(count);
  }
  for (const Placement& b : blocks) {
    for (Index c = 0; c < b.pattern->cols; ++c) {
      for (Index k = b.pattern->colptr[c]; k < b.pattern->colptr[c + 1]; ++k)
        entries.push_back(placed(b, b.pattern->rowind[k], c));
    }
  }
  pattern_ = MakePattern(size, size, std::move(entries));
  runs_.resize(blocks.size());
  shifts_.resize(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Placement& b = blocks[i];
    std::vector<Run>& runs = runs_[i];
    // Column by column placement: entry k of column c at slot k + shift[c] (untransposed blocks
    // whose column entries land in consecutive slots).
    std::vector<Index> shift(static_cast<std::size_t>(b.pattern->cols), 0);
    bool by_column = !b.transposed;
    for (Index c = 0; c < b.pattern->cols; ++c) {
      for (Index k = b.pattern->colptr[c]; k < b.pattern->colptr[c + 1]; ++k) {
        const auto [row, col] = placed(b, b.pattern->rowind[k], c);
        const Index slot = pattern_.Find(row, col);
        if (k == b.pattern->colptr[c]) {
          shift[static_cast<std::size_t>(c)] = slot - k;
        } else if (slot - k != shift[static_cast<std::size_t>(c)]) {
          by_column = false;
        }
        if (!runs.empty() && runs.back().entry + runs.back().length == k &&
            runs.back().slot + runs.back().length == slot) {
          ++runs.back().length;
        } else {
          runs.push_back({k, slot, 1});
        }
      }
    }
    runs.shrink_to_fit();
    if (by_column) shifts_[i] = std::move(shift);
  }
}

BlockValues BlockSystem::Placed(int block, std::span<double> values) const {
  const auto b = static_cast<std::size_t>(block);
  if (b >= shifts_.size() || shifts_[b].empty()) {
    throw std::logic_error("BlockSystem::Placed: block " + std::to_string(block) + " is not placed column by column");
  }
  if (static_cast<Index>(values.size()) != pattern_.nnz())
    throw std::logic_error("BlockSystem::Placed: wrong values size");
  return BlockValues(values, shifts_[b]);
}

void BlockSystem::Scatter(int block, double w, std::span<const double> block_values, std::span<double> values) const {
  for (const Run& run : runs_[static_cast<std::size_t>(block)]) {
    const double* in = block_values.data() + run.entry;
    double* out = values.data() + run.slot;
    for (Index i = 0; i < run.length; ++i) out[i] += w * in[i];
  }
}

void BlockSystem::Assign(int block, double w, std::span<const double> block_values, std::span<double> values) const {
  for (const Run& run : runs_[static_cast<std::size_t>(block)]) {
    const double* in = block_values.data() + run.entry;
    double* out = values.data() + run.slot;
    for (Index i = 0; i < run.length; ++i) out[i] = w * in[i];
  }
}

void BlockSystem::Zero(int block, std::span<double> values) const {
  for (const Run& run : runs_[static_cast<std::size_t>(block)]) std::fill_n(values.data() + run.slot, run.length, 0.0);
}

}  // namespace ancf
