// Rank check of Phi_q by column-pivoted QR, restricted to the coordinates constraints touch.
#include "engine/assembly/constraint_rank.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/QR>

#include "engine/assembly/scales.hpp"
#include "engine/base/format.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

int Rank(const Eigen::MatrixXd& rows) {
  if (rows.rows() == 0) return 0;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(rows.transpose());
  qr.setThreshold(kConstraintRankThreshold);
  return static_cast<int>(qr.rank());
}

// Phi_q at (at, q) as a dense matrix over the coordinates the constraints touch (the rank is
// unchanged by dropping zero columns).
Eigen::MatrixXd TouchedJacobian(const Assembly& assembly, const Instant& at, const Eigen::VectorXd& q) {
  std::vector<double> gvals(static_cast<std::size_t>(assembly.g_pattern().nnz()));
  assembly.CalcConstraintJacobian(at, q, gvals);
  const CscPattern& p = assembly.g_pattern();
  std::map<Index, Index> column;
  for (Index c = 0; c < p.cols; ++c) {
    if (p.colptr[c + 1] > p.colptr[c]) column.emplace(c, static_cast<Index>(column.size()));
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(assembly.num_lambda(), static_cast<Index>(column.size()));
  for (const auto& [c, j] : column) {
    for (Index k = p.colptr[c]; k < p.colptr[c + 1]; ++k) G(p.rowind[k], j) = gvals[k];
  }
  return G;
}

}  // namespace

std::vector<RedundantEquation> RemoveRedundantEquations(Model& model, const Instant& at, const Eigen::VectorXd& q) {
  std::vector<RedundantEquation> removed;
  std::vector<std::vector<int>> kept;
  {
    const Assembly assembly(model);
    if (assembly.num_lambda() == 0) return removed;
    const Eigen::MatrixXd G = TouchedJacobian(assembly, at, q);
    if (Rank(G) == G.rows()) return removed;
    Eigen::VectorXd phi(assembly.num_lambda());
    assembly.CalcPhi(at, q, phi);
    const double length = Scales(assembly).length;
    // Gram-Schmidt (twice, for orthogonality to round-off) over the rows in model order.
    std::vector<Eigen::VectorXd> basis;
    const auto& constraints = model.constraints();
    for (std::size_t c = 0; c < constraints.size(); ++c) {
      kept.emplace_back();
      for (int r = 0; r < constraints[c]->size(); ++r) {
        const Index row = assembly.constraint_offset(static_cast<int>(c)) + r;
        Eigen::VectorXd w = G.row(row).transpose();
        const double norm = w.norm();
        for (int pass = 0; pass < 2; ++pass) {
          for (const Eigen::VectorXd& b : basis) w -= b.dot(w) * b;
        }
        if (w.norm() > kConstraintRankThreshold * norm) {
          basis.push_back(w / w.norm());
          kept.back().push_back(r);
          continue;
        }
        // Dependent: redundant if it holds, conflicting otherwise.
        bool on_positions = false;
        for (int dof : constraints[c]->dofs()) on_positions = on_positions || dof % kNodeDofs < 3;
        const double tolerance = kRedundantConflictTolerance * (on_positions ? length : 1.0);
        if (!(std::abs(phi(row)) <= tolerance)) {
          throw std::invalid_argument(model.ConstraintName(static_cast<int>(c)) +
                                      " conflicts with the constraints before it: its equation " + std::to_string(r) +
                                      " depends on theirs but is violated by " + FormatNumber(phi(row)));
        }
        removed.push_back({static_cast<int>(c), r, model.ConstraintName(static_cast<int>(c))});
      }
    }
  }
  for (std::size_t c = 0; c < kept.size(); ++c) {
    if (static_cast<int>(kept[c].size()) < model.constraints()[c]->size())
      model.KeepConstraintRows(static_cast<int>(c), kept[c]);
  }
  CheckConstraintRank(Assembly(model), at, q);
  return removed;
}

void CheckConstraintRank(const Assembly& assembly, const Instant& at, const Eigen::VectorXd& q) {
  const int m = assembly.num_lambda();
  if (m == 0) return;
  const Eigen::MatrixXd G = TouchedJacobian(assembly, at, q);
  if (Rank(G) == m) return;
  // Deficient: find the first constraint that adds fewer independent rows than equations.
  const auto& constraints = assembly.model().constraints();
  int rank_before = 0;
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const int end = assembly.constraint_offset(static_cast<int>(c)) + constraints[c]->size();
    const int rank = Rank(G.topRows(end));
    if (rank < rank_before + constraints[c]->size()) {
      throw std::invalid_argument(assembly.model().ConstraintName(static_cast<int>(c)) +
                                  " is redundant with or conflicts with the constraints before it: Phi_q has rank " +
                                  std::to_string(rank) + " < " + std::to_string(end) +
                                  " equations; remove the repeated support");
    }
    rank_before = rank;
  }
}

}  // namespace ancf
