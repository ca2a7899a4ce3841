// Dense-block LU (see block_lu.hpp).
#include "engine/linalg/block_lu.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

#include <amd.h>

#include "engine/base/isa.hpp"

namespace ancf {
namespace block_lu {
#ifdef ANCFDAE_KERNEL_NATIVE
namespace native {
bool Factor(const Plan& plan, double* data, const double* row_scale);
void Solve(const Plan& plan, const double* data, double* x);
}  // namespace native
#else
namespace sse2 {
bool Factor(const Plan& plan, double* data, const double* row_scale);
void Solve(const Plan& plan, const double* data, double* x);
}  // namespace sse2
namespace avx2 {
bool Factor(const Plan& plan, double* data, const double* row_scale);
void Solve(const Plan& plan, const double* data, double* x);
}  // namespace avx2
namespace avx512 {
bool Factor(const Plan& plan, double* data, const double* row_scale);
void Solve(const Plan& plan, const double* data, double* x);
}  // namespace avx512
#endif
}  // namespace block_lu

namespace {

using block_lu::kMaxBlock;

// The rows of column c below row_limit (its part in the rows [0, row_limit)).
std::span<const Index> ColumnRows(const CscPattern& p, Index c, Index row_limit) {
  const auto* begin = p.rowind.data() + p.colptr[static_cast<std::size_t>(c)];
  const auto* end = p.rowind.data() + p.colptr[static_cast<std::size_t>(c) + 1];
  return {begin, static_cast<std::size_t>(std::lower_bound(begin, end, row_limit) - begin)};
}

// The copies of the numerical part (block_lu_<isa>.cpp), listed as isa::Built().
#ifdef ANCFDAE_KERNEL_NATIVE
constexpr block_lu::Copy kCopies[] = {{&block_lu::native::Factor, &block_lu::native::Solve}};
#else
constexpr block_lu::Copy kCopies[] = {{&block_lu::avx512::Factor, &block_lu::avx512::Solve},
                                      {&block_lu::avx2::Factor, &block_lu::avx2::Solve},
                                      {&block_lu::sse2::Factor, &block_lu::sse2::Solve}};
#endif

// to[i] = from[i] and scale[i] = max(scale[i], |from[i]|) for i < n.
void CopyRun(const double* __restrict from, double* __restrict to, double* __restrict scale, Index n) {
  for (Index i = 0; i < n; ++i) {
    to[i] = from[i];
    const double a = std::abs(from[i]);
    scale[i] = scale[i] < a ? a : scale[i];
  }
}

}  // namespace

BlockLu::BlockLu(const CscPattern& pattern, Index num_multipliers) : BlockLu(pattern, num_multipliers, isa::Active()) {}

BlockLu::BlockLu(const CscPattern& pattern, Index num_multipliers, std::size_t isa)
    : n_(pattern.cols), copy_(&kCopies[isa]) {
  const Index n = n_;
  const Index nq = n - num_multipliers;
  if (n == 0) return;

  // Blocks: consecutive coordinate columns whose coordinate rows are the same; then consecutive
  // multiplier columns that touch the same coordinate blocks. Blocks are listed in column order.
  std::vector<Index> block_of(static_cast<std::size_t>(n));
  std::vector<Index> start{0};
  for (Index c = 1; c < nq; ++c) {
    const auto prev = ColumnRows(pattern, c - 1, nq);
    const auto rows = ColumnRows(pattern, c, nq);
    const bool same = std::equal(prev.begin(), prev.end(), rows.begin(), rows.end());
    if (!same || c - start.back() >= kMaxBlock) start.push_back(c);
  }
  const Index num_coordinate_blocks = nq > 0 ? static_cast<Index>(start.size()) : 0;
  if (nq == 0) start.clear();
  for (std::size_t b = 0; b < start.size(); ++b) {
    const Index end = b + 1 < start.size() ? start[b + 1] : nq;
    for (Index c = start[b]; c < end; ++c) block_of[static_cast<std::size_t>(c)] = static_cast<Index>(b);
  }
  // The coordinate blocks a multiplier column touches, sorted and unique.
  const auto touched = [&](Index c) {
    std::vector<Index> blocks;
    for (Index r : ColumnRows(pattern, c, nq)) blocks.push_back(block_of[static_cast<std::size_t>(r)]);
    blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
    return blocks;
  };
  std::vector<Index> previous_touched;
  for (Index c = nq; c < n; ++c) {
    std::vector<Index> now = touched(c);
    if (c == nq || now != previous_touched || c - start.back() >= kMaxBlock) start.push_back(c);
    block_of[static_cast<std::size_t>(c)] = static_cast<Index>(start.size()) - 1;
    previous_touched = std::move(now);
  }
  const Index num_blocks = static_cast<Index>(start.size());
  start.push_back(n);
  usable_ = static_cast<double>(n) >= kMinMeanBlock * static_cast<double>(num_blocks);
  if (!usable_) return;

  // Block adjacency (without the diagonal).
  std::vector<std::vector<Index>> adjacent(static_cast<std::size_t>(num_blocks));
  for (Index c = 0; c < n; ++c) {
    const Index bc = block_of[static_cast<std::size_t>(c)];
    for (Index e = pattern.colptr[static_cast<std::size_t>(c)]; e < pattern.colptr[static_cast<std::size_t>(c) + 1];
         ++e) {
      const Index br = block_of[static_cast<std::size_t>(pattern.rowind[static_cast<std::size_t>(e)])];
      if (br == bc) continue;
      adjacent[static_cast<std::size_t>(bc)].push_back(br);
      adjacent[static_cast<std::size_t>(br)].push_back(bc);
    }
  }
  for (auto& a : adjacent) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }

  // Order: AMD on the coordinate blocks, with the coordinates of each multiplier block joined
  // (the fill its elimination brings); each multiplier block follows its last coordinate block.
  std::vector<Index> sequence;
  sequence.reserve(static_cast<std::size_t>(num_blocks));
  {
    std::vector<std::vector<SuiteSparse_long>> graph(static_cast<std::size_t>(num_coordinate_blocks));
    for (Index b = 0; b < num_blocks; ++b) {
      const auto& a = adjacent[static_cast<std::size_t>(b)];
      if (b < num_coordinate_blocks) {
        for (Index j : a) {
          if (j < num_coordinate_blocks) graph[static_cast<std::size_t>(b)].push_back(j);
        }
      } else {
        for (Index i : a) {
          for (Index j : a) {
            if (i != j) graph[static_cast<std::size_t>(i)].push_back(j);
          }
        }
      }
    }
    std::vector<SuiteSparse_long> colptr{0}, rowind;
    for (auto& g : graph) {
      std::sort(g.begin(), g.end());
      g.erase(std::unique(g.begin(), g.end()), g.end());
      rowind.insert(rowind.end(), g.begin(), g.end());
      colptr.push_back(static_cast<SuiteSparse_long>(rowind.size()));
    }
    std::vector<SuiteSparse_long> amd(static_cast<std::size_t>(num_coordinate_blocks));
    if (num_coordinate_blocks > 0 &&
        amd_l_order(num_coordinate_blocks, colptr.data(), rowind.data(), amd.data(), nullptr, nullptr) < AMD_OK) {
      usable_ = false;
      return;
    }
    std::vector<Index> rank(static_cast<std::size_t>(num_coordinate_blocks));
    for (Index k = 0; k < num_coordinate_blocks; ++k)
      rank[static_cast<std::size_t>(amd[static_cast<std::size_t>(k)])] = k;
    // Multiplier blocks by the rank of their last coordinate block (none: at the end).
    std::vector<std::pair<Index, Index>> multipliers;
    for (Index b = num_coordinate_blocks; b < num_blocks; ++b) {
      Index last = num_coordinate_blocks;
      const auto& a = adjacent[static_cast<std::size_t>(b)];
      if (!a.empty()) {
        last = 0;
        for (Index j : a) last = std::max(last, rank[static_cast<std::size_t>(j)]);
      }
      multipliers.emplace_back(last, b);
    }
    std::stable_sort(multipliers.begin(), multipliers.end());
    std::size_t next = 0;
    for (Index k = 0; k <= num_coordinate_blocks; ++k) {
      if (k < num_coordinate_blocks) sequence.push_back(amd[static_cast<std::size_t>(k)]);
      for (; next < multipliers.size() && multipliers[next].first == k; ++next)
        sequence.push_back(multipliers[next].second);
    }
  }
  std::vector<Index> step_of(static_cast<std::size_t>(num_blocks));
  for (Index k = 0; k < num_blocks; ++k) step_of[static_cast<std::size_t>(sequence[static_cast<std::size_t>(k)])] = k;

  // Symbolic factorization on the block graph: the later blocks of step k are its later
  // neighbours and those of its children in the elimination tree.
  std::vector<std::vector<Index>> later(static_cast<std::size_t>(num_blocks));
  std::vector<std::vector<Index>> children(static_cast<std::size_t>(num_blocks));
  first_.resize(static_cast<std::size_t>(num_blocks));
  size_.resize(static_cast<std::size_t>(num_blocks));
  for (Index k = 0; k < num_blocks; ++k) {
    const Index b = sequence[static_cast<std::size_t>(k)];
    first_[static_cast<std::size_t>(k)] = start[static_cast<std::size_t>(b)];
    size_[static_cast<std::size_t>(k)] = start[static_cast<std::size_t>(b) + 1] - start[static_cast<std::size_t>(b)];
    std::vector<Index> s;
    for (Index j : adjacent[static_cast<std::size_t>(b)]) {
      if (step_of[static_cast<std::size_t>(j)] > k) s.push_back(step_of[static_cast<std::size_t>(j)]);
    }
    std::sort(s.begin(), s.end());
    for (Index child : children[static_cast<std::size_t>(k)]) {
      std::vector<Index> merged;
      const auto& cs = later[static_cast<std::size_t>(child)];
      std::set_union(s.begin(), s.end(), std::upper_bound(cs.begin(), cs.end(), k), cs.end(),
                     std::back_inserter(merged));
      s = std::move(merged);
    }
    if (!s.empty()) children[static_cast<std::size_t>(s.front())].push_back(k);
    later[static_cast<std::size_t>(k)] = std::move(s);
  }

  // Storage and panel offsets.
  Index cursor = 0;
  struct_begin_.push_back(0);
  for (Index k = 0; k < num_blocks; ++k) {
    const Index b = size_[static_cast<std::size_t>(k)];
    Index h = 0;
    for (Index j : later[static_cast<std::size_t>(k)]) {
      struct_.push_back(j);
      offset_.push_back(h);
      h += size_[static_cast<std::size_t>(j)];
    }
    struct_begin_.push_back(static_cast<Index>(struct_.size()));
    height_.push_back(h);
    diag_.push_back(cursor);
    lower_.push_back(cursor + b * b);
    upper_.push_back(cursor + b * b + h * b);
    cursor += b * b + 2 * h * b;
  }
  data_.assign(static_cast<std::size_t>(cursor), 0.0);
  // Offset of step j in the panel of step k (j must be in it).
  const auto panel_offset = [&](Index k, Index j) {
    const auto* begin = struct_.data() + struct_begin_[static_cast<std::size_t>(k)];
    const auto* end = struct_.data() + struct_begin_[static_cast<std::size_t>(k) + 1];
    const auto* it = std::lower_bound(begin, end, j);
    return offset_[static_cast<std::size_t>(it - struct_.data())];
  };
  // Schur targets.
  target_begin_.push_back(0);
  for (Index k = 0; k < num_blocks; ++k) {
    for (Index a = struct_begin_[static_cast<std::size_t>(k)]; a < struct_begin_[static_cast<std::size_t>(k) + 1];
         ++a) {
      for (Index c = struct_begin_[static_cast<std::size_t>(k)]; c < struct_begin_[static_cast<std::size_t>(k) + 1];
           ++c) {
        const Index i = struct_[static_cast<std::size_t>(a)], j = struct_[static_cast<std::size_t>(c)];
        if (i == j) {
          targets_.push_back({diag_[static_cast<std::size_t>(i)], size_[static_cast<std::size_t>(i)]});
        } else if (i < j) {
          targets_.push_back(
              {upper_[static_cast<std::size_t>(i)] + panel_offset(i, j) * size_[static_cast<std::size_t>(i)],
               size_[static_cast<std::size_t>(i)]});
        } else {
          targets_.push_back(
              {lower_[static_cast<std::size_t>(j)] + panel_offset(j, i), height_[static_cast<std::size_t>(j)]});
        }
      }
    }
    target_begin_.push_back(static_cast<Index>(targets_.size()));
  }
  // Runs of pattern entries into data_.
  for (Index c = 0; c < n; ++c) {
    const Index bc = block_of[static_cast<std::size_t>(c)];
    const Index k = step_of[static_cast<std::size_t>(bc)];
    const Index lc = c - start[static_cast<std::size_t>(bc)];
    for (Index e = pattern.colptr[static_cast<std::size_t>(c)]; e < pattern.colptr[static_cast<std::size_t>(c) + 1];
         ++e) {
      const Index r = pattern.rowind[static_cast<std::size_t>(e)];
      const Index br = block_of[static_cast<std::size_t>(r)];
      const Index kr = step_of[static_cast<std::size_t>(br)];
      const Index lr = r - start[static_cast<std::size_t>(br)];
      Index to = 0;
      if (kr == k) {
        to = diag_[static_cast<std::size_t>(k)] + lc * size_[static_cast<std::size_t>(k)] + lr;
      } else if (kr > k) {
        to = lower_[static_cast<std::size_t>(k)] + lc * height_[static_cast<std::size_t>(k)] + panel_offset(k, kr) + lr;
      } else {
        to = upper_[static_cast<std::size_t>(kr)] + (panel_offset(kr, k) + lc) * size_[static_cast<std::size_t>(kr)] +
             lr;
      }
      if (!runs_.empty() && runs_.back().from + runs_.back().length == e &&
          runs_.back().to + runs_.back().length == to && runs_.back().row + runs_.back().length == r) {
        ++runs_.back().length;
      } else {
        runs_.push_back({e, to, 1, r});
      }
    }
  }
  // The slots no entry writes (fill, and the structural zeros of the dense blocks), to zero.
  std::vector<Run> by_slot = runs_;
  std::sort(by_slot.begin(), by_slot.end(), [](const Run& x, const Run& y) { return x.to < y.to; });
  Index covered = 0;
  for (const Run& run : by_slot) {
    if (run.to > covered) zeros_.push_back({0, covered, run.to - covered, 0});
    covered = std::max(covered, run.to + run.length);
  }
  if (cursor > covered) zeros_.push_back({0, covered, cursor - covered, 0});
  row_scale_.assign(static_cast<std::size_t>(n), 0.0);
  plan_ = {num_blocks,           first_.data(),   size_.data(),  height_.data(), struct_begin_.data(),
           struct_.data(),       offset_.data(),  diag_.data(),  lower_.data(),  upper_.data(),
           target_begin_.data(), targets_.data(), kMaxMultiplier};
}

bool BlockLu::Factor(std::span<const double> values) {
  if (!usable_) return false;
  double* data = data_.data();
  for (const Run& run : zeros_) std::fill_n(data + run.to, run.length, 0.0);
  // The values into their blocks, and the row scales of the multiplier bound.
  double* scale = row_scale_.data();
  std::fill(row_scale_.begin(), row_scale_.end(), 0.0);
  for (const Run& run : runs_) CopyRun(values.data() + run.from, data + run.to, scale + run.row, run.length);
  return copy_->factor(plan_, data, scale);
}

void BlockLu::Solve(Eigen::Ref<Eigen::VectorXd> rhs) const { copy_->solve(plan_, data_.data(), rhs.data()); }

}  // namespace ancf
