// The KKT system (see kkt_system.hpp).
#include "engine/linalg/kkt_system.hpp"

#include <algorithm>

namespace ancf {
namespace {

// Block indices of the placements: H, G below it, G^T beside it, and the padding.
enum Block { kH = 0, kG = 1, kGt = 2, kPadding = 3 };

// The placements of H and G (n x n and m x n), and of the padding when there is one.
std::vector<BlockSystem::Placement> Placements(const CscPattern& h, const CscPattern& g, const CscPattern* padding) {
  std::vector<BlockSystem::Placement> blocks{{&h, 0, 0, false}, {&g, h.rows, 0, false}, {&g, 0, h.rows, true}};
  if (padding != nullptr) blocks.push_back({padding, 0, 0, false});
  return blocks;
}

}  // namespace

KktSystem::KktSystem(const CscPattern& h, const CscPattern& g, RowScaling scaling, Factorization factorization)
    : n_(h.rows),
      m_(g.rows),
      scaling_(scaling),
      system_(n_ + m_, Placements(h, g, nullptr)),
      use_blocks_(factorization == Factorization::kBlocks) {
  if (!use_blocks_) return;
  blocks_ = std::make_unique<BlockLu>(system_.pattern(), m_);
  // The entries the block LU's dense blocks hold outside the pattern, when they are all outside
  // H (the joints' blocks: the structural zeros of G's blocks, the multipliers' diagonal blocks
  // and their fill), become explicit zeros of the pattern, so that it factorizes in place. Fill
  // inside H (a joint between two blocks that a third block, eliminated before them, couples:
  // two nodes of one beam two apart) would split H's columns: such patterns are copied.
  const auto& missing = blocks_->missing();
  const bool outside_h = std::all_of(missing.begin(), missing.end(),
                                     [&](const auto& entry) { return entry.first >= n_ || entry.second >= n_; });
  if (!blocks_->usable() || blocks_->in_place() || !outside_h) return;
  padding_ = MakePattern(n_ + m_, n_ + m_, missing);
  system_ = BlockSystem(n_ + m_, Placements(h, g, &padding_));
  blocks_->Relayout(system_.pattern());
}

std::span<double> KktSystem::values() {
  if (values_.empty()) values_.assign(static_cast<std::size_t>(system_.pattern().nnz()), 0.0);
  return values_;
}

void KktSystem::AddToH(double w, std::span<const double> h_values, std::span<double> values) const {
  system_.Scatter(kH, w, h_values, values);
}

void KktSystem::AddConstraintJacobian(std::span<const double> g_values, std::span<double> values) const {
  system_.Scatter(kG, 1.0, g_values, values);
  system_.Scatter(kGt, 1.0, g_values, values);
}

void KktSystem::SetConstraintJacobian(std::span<const double> g_values) {
  system_.Assign(kG, 1.0, g_values, values());
  system_.Assign(kGt, 1.0, g_values, values());
}

KluSolver& KktSystem::Klu() {
  if (!klu_) klu_ = std::make_unique<KluSolver>(system_.pattern(), scaling_);
  return *klu_;
}

// The block LU, while it is in use: on its first failure (a pivot it cannot take inside a
// block, or multiplier growth) the system turns to KLU for good, so that a run does not pay
// for a failed attempt at every matrix. The padding is zeroed first (no assembly writes it).
bool KktSystem::TryBlocks() {
  blocks_ok_ = false;
  values_consumed_ = false;
  if (padding_.nnz() > 0) system_.Zero(kPadding, values());
  if (!use_blocks_) return false;
  blocks_ok_ = blocks_->Factor(values());
  values_consumed_ = blocks_->in_place();
  use_blocks_ = blocks_ok_;
  return blocks_ok_;
}

bool KktSystem::Factor() { return TryBlocks() || (!values_consumed_ && Klu().Factor(values())); }

bool KktSystem::Refactor() { return TryBlocks() || (!values_consumed_ && Klu().Refactor(values())); }

bool KktSystem::Solve(Eigen::Ref<Eigen::VectorXd> rhs) const {
  if (blocks_ok_) {
    if (rhs.size() != n_ + m_) return false;
    blocks_->Solve(rhs);
    return true;
  }
  return klu_ && klu_->Solve(rhs);
}

bool KktSystem::SolveScaled(double s, const Eigen::Ref<const Eigen::VectorXd>& r,
                            Eigen::Ref<Eigen::VectorXd> dx) const {
  dx.head(n_) = -s * r.head(n_);
  dx.tail(m_) = -r.tail(m_);
  if (!Solve(dx)) return false;
  dx.tail(m_) /= s;
  return true;
}

}  // namespace ancf
