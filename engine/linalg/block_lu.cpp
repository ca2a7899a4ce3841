// Dense-block LU (see block_lu.hpp).
#include "engine/linalg/block_lu.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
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

// scale[i] = max(scale[i], |from[i]|) for i < n.
void ScaleRun(const double* __restrict from, double* __restrict scale, Index n) {
  for (Index i = 0; i < n; ++i) {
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

  struct_begin_.push_back(0);
  for (Index k = 0; k < num_blocks; ++k) {
    for (Index j : later[static_cast<std::size_t>(k)]) struct_.push_back(j);
    struct_begin_.push_back(static_cast<Index>(struct_.size()));
  }
  unknown_step_.resize(static_cast<std::size_t>(n));
  for (Index c = 0; c < n; ++c)
    unknown_step_[static_cast<std::size_t>(c)] =
        step_of[static_cast<std::size_t>(block_of[static_cast<std::size_t>(c)])];
  Relayout(pattern);
}

void BlockLu::Relayout(const CscPattern& pattern) {
  if (!usable_) return;
  const Index n = n_;
  const Index num_blocks = static_cast<Index>(size_.size());
  nnz_ = pattern.nnz();
  diag_.clear();
  lower_.clear();
  upper_.clear();
  target_begin_.clear();
  targets_.clear();
  missing_.clear();
  runs_.clear();
  zeros_.clear();
  std::vector<double>().swap(data_);  // a copying layout's storage, released
  // Index into struct_ of the later step j of step k (j must be one).
  const auto later_index = [&](Index k, Index j) {
    const auto* begin = struct_.data() + struct_begin_[static_cast<std::size_t>(k)];
    const auto* end = struct_.data() + struct_begin_[static_cast<std::size_t>(k) + 1];
    const auto* it = std::lower_bound(begin, end, j);
    if (it == end || *it != j)
      throw std::logic_error("BlockLu::Relayout: the pattern couples blocks the analysis did not");
    return static_cast<std::size_t>(it - struct_.data());
  };

  // The blocks: in the values when each lies in the pattern (in place), else in data_, one after
  // the other. A block in the pattern: rows [r0, r0 + rows) present in each of its columns
  // [c0, c0 + cols), whose slots are equally spaced; {slot of (r0, c0), spacing}, or offset -1.
  const auto in_pattern = [&](Index r0, Index rows, Index c0, Index cols) -> block_lu::Block {
    Index slot0 = -1, ld = rows;
    for (Index j = 0; j < cols; ++j) {
      const Index slot = pattern.Find(r0, c0 + j);
      if (slot < 0 || pattern.Find(r0 + rows - 1, c0 + j) != slot + rows - 1) return {-1, 0};
      if (j == 0) {
        slot0 = slot;
      } else if (j == 1) {
        ld = slot - slot0;
      } else if (slot != slot0 + j * ld) {
        return {-1, 0};
      }
    }
    return {slot0, ld};
  };
  // The block of rows of step kr and columns of step kc in the pattern (its missing entries
  // listed when it is not).
  in_place_ = true;
  const auto place = [&](Index kr, Index kc) -> block_lu::Block {
    const Index r0 = first_[static_cast<std::size_t>(kr)], rows = size_[static_cast<std::size_t>(kr)];
    const Index c0 = first_[static_cast<std::size_t>(kc)], cols = size_[static_cast<std::size_t>(kc)];
    const block_lu::Block in = in_pattern(r0, rows, c0, cols);
    if (in.offset < 0) {
      in_place_ = false;
      for (Index c = c0; c < c0 + cols; ++c) {
        for (Index r = r0; r < r0 + rows; ++r) {
          if (pattern.Find(r, c) < 0) missing_.emplace_back(r, c);
        }
      }
    }
    return in;
  };
  for (Index k = 0; k < num_blocks; ++k) {
    diag_.push_back(place(k, k));
    for (Index a = struct_begin_[static_cast<std::size_t>(k)]; a < struct_begin_[static_cast<std::size_t>(k) + 1];
         ++a) {
      lower_.push_back(place(struct_[static_cast<std::size_t>(a)], k));
      upper_.push_back(place(k, struct_[static_cast<std::size_t>(a)]));
    }
  }
  Index cursor = 0;
  if (!in_place_) {
    // Every block in data_, one after the other.
    std::sort(missing_.begin(), missing_.end(), [](const auto& x, const auto& y) {
      return x.second != y.second ? x.second < y.second : x.first < y.first;
    });
    const auto own = [&](Index kr, Index kc) {
      const block_lu::Block b{cursor, size_[static_cast<std::size_t>(kr)]};
      cursor += size_[static_cast<std::size_t>(kr)] * size_[static_cast<std::size_t>(kc)];
      return b;
    };
    for (Index k = 0; k < num_blocks; ++k) {
      diag_[static_cast<std::size_t>(k)] = own(k, k);
      for (Index a = struct_begin_[static_cast<std::size_t>(k)]; a < struct_begin_[static_cast<std::size_t>(k) + 1];
           ++a) {
        lower_[static_cast<std::size_t>(a)] = own(struct_[static_cast<std::size_t>(a)], k);
        upper_[static_cast<std::size_t>(a)] = own(k, struct_[static_cast<std::size_t>(a)]);
      }
    }
    data_.assign(static_cast<std::size_t>(cursor), 0.0);
  }
  // The block holding entry (rows of step kr, columns of step kc).
  const auto block = [&](Index kr, Index kc) -> const block_lu::Block& {
    if (kr == kc) return diag_[static_cast<std::size_t>(kc)];
    return kr > kc ? lower_[later_index(kc, kr)] : upper_[later_index(kr, kc)];
  };
  // Schur targets.
  target_begin_.push_back(0);
  for (Index k = 0; k < num_blocks; ++k) {
    for (Index a = struct_begin_[static_cast<std::size_t>(k)]; a < struct_begin_[static_cast<std::size_t>(k) + 1];
         ++a) {
      for (Index c = struct_begin_[static_cast<std::size_t>(k)]; c < struct_begin_[static_cast<std::size_t>(k) + 1];
           ++c) {
        targets_.push_back(block(struct_[static_cast<std::size_t>(a)], struct_[static_cast<std::size_t>(c)]));
      }
    }
    target_begin_.push_back(static_cast<Index>(targets_.size()));
  }
  // Runs of pattern entries: into their blocks in data_, and for the row scales.
  for (Index c = 0; c < n; ++c) {
    const Index k = unknown_step_[static_cast<std::size_t>(c)];
    const Index lc = c - first_[static_cast<std::size_t>(k)];
    for (Index e = pattern.colptr[static_cast<std::size_t>(c)]; e < pattern.colptr[static_cast<std::size_t>(c) + 1];
         ++e) {
      const Index r = pattern.rowind[static_cast<std::size_t>(e)];
      const Index kr = unknown_step_[static_cast<std::size_t>(r)];
      const block_lu::Block& b = block(kr, k);
      const Index to = b.offset + lc * b.ld + (r - first_[static_cast<std::size_t>(kr)]);
      if (!runs_.empty() && runs_.back().from + runs_.back().length == e &&
          runs_.back().to + runs_.back().length == to && runs_.back().row + runs_.back().length == r) {
        ++runs_.back().length;
      } else {
        runs_.push_back({e, to, 1, r});
      }
    }
  }
  if (!in_place_) {
    // The slots no entry writes (fill, and the structural zeros of the dense blocks), to zero.
    std::vector<Run> by_slot = runs_;
    std::sort(by_slot.begin(), by_slot.end(), [](const Run& x, const Run& y) { return x.to < y.to; });
    Index covered = 0;
    for (const Run& run : by_slot) {
      if (run.to > covered) zeros_.push_back({0, covered, run.to - covered, 0});
      covered = std::max(covered, run.to + run.length);
    }
    if (cursor > covered) zeros_.push_back({0, covered, cursor - covered, 0});
  }
  row_scale_.assign(static_cast<std::size_t>(n), 0.0);
  factors_ = data_.data();
  plan_ = {num_blocks,    first_.data(), size_.data(),         struct_begin_.data(), struct_.data(), diag_.data(),
           lower_.data(), upper_.data(), target_begin_.data(), targets_.data(),      kMaxMultiplier};
}

bool BlockLu::Factor(std::span<double> values) {
  if (!usable_ || static_cast<Index>(values.size()) != nnz_) return false;
  // The row scales of the multiplier bound; the values into their blocks unless in place.
  double* scale = row_scale_.data();
  std::fill(row_scale_.begin(), row_scale_.end(), 0.0);
  for (const Run& run : runs_) ScaleRun(values.data() + run.from, scale + run.row, run.length);
  double* data = values.data();
  if (!in_place_) {
    data = data_.data();
    for (const Run& run : zeros_) std::fill_n(data + run.to, run.length, 0.0);
    for (const Run& run : runs_) std::copy_n(values.data() + run.from, run.length, data + run.to);
  }
  factors_ = data;
  return copy_->factor(plan_, data, scale);
}

void BlockLu::Solve(Eigen::Ref<Eigen::VectorXd> rhs) const { copy_->solve(plan_, factors_, rhs.data()); }

}  // namespace ancf
