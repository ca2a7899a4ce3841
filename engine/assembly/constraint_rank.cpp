// Rank check of Phi_q by column-pivoted QR, restricted to the coordinates constraints touch.
#include "engine/assembly/constraint_rank.hpp"

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/QR>

namespace ancf {
namespace {

int Rank(const Eigen::MatrixXd& rows) {
  if (rows.rows() == 0) return 0;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(rows.transpose());
  qr.setThreshold(kConstraintRankThreshold);
  return static_cast<int>(qr.rank());
}

}  // namespace

void CheckConstraintRank(const Assembly& assembly, const Instant& at, const Eigen::VectorXd& q) {
  const int m = assembly.num_lambda();
  if (m == 0) return;
  std::vector<double> gvals(static_cast<std::size_t>(assembly.g_pattern().nnz()));
  assembly.CalcConstraintJacobian(at, q, gvals);
  // Dense copy of the touched columns only (rank is unchanged by dropping zero columns).
  const CscPattern& p = assembly.g_pattern();
  std::map<Index, Index> column;
  for (Index c = 0; c < p.cols; ++c) {
    if (p.colptr[c + 1] > p.colptr[c]) column.emplace(c, static_cast<Index>(column.size()));
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, static_cast<Index>(column.size()));
  for (const auto& [c, j] : column) {
    for (Index k = p.colptr[c]; k < p.colptr[c + 1]; ++k) G(p.rowind[k], j) = gvals[k];
  }
  if (Rank(G) == m) return;
  // Deficient: find the first constraint that adds fewer independent rows than equations.
  const auto& constraints = assembly.model().constraints();
  int rank_before = 0;
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const int end = assembly.constraint_offset(static_cast<int>(c)) + constraints[c]->size();
    const int rank = Rank(G.topRows(end));
    if (rank < rank_before + constraints[c]->size()) {
      throw std::invalid_argument("constraint " + std::to_string(c) + " (" + constraints[c]->Describe() +
                                  ") is redundant with or conflicts with the constraints before it: Phi_q has rank " +
                                  std::to_string(rank) + " < " + std::to_string(end) +
                                  " equations; remove the repeated support");
    }
    rank_before = rank;
  }
}

}  // namespace ancf
