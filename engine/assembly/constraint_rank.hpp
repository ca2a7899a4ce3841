// Detection of redundant or conflicting constraints: Phi_q must have full row rank at the
// configuration where an analysis starts, otherwise the multipliers are not unique and the
// KKT matrices are singular (docs/theory.md §5.4).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/assembly/assembly.hpp"

namespace ancf {

// Relative rank threshold: a pivot of the column-pivoted QR of Phi_q^T below this fraction of
// the largest one counts as zero.
inline constexpr double kConstraintRankThreshold = 1e-10;

// Throws std::invalid_argument naming the first constraint (in model order) whose rows are
// linearly dependent on the rows of the constraints before it (or on its own rows).
void CheckConstraintRank(const Assembly& assembly, const Instant& at, const Eigen::VectorXd& q);

// An equation found redundant at the start: constraint index, its row, and the constraint's
// name (Model::ConstraintName, before the removal).
struct RedundantEquation {
  int constraint = 0;
  int row = 0;
  std::string description;
};

// Largest |Phi| of an equation found redundant, relative to the model's length (or 1 for a
// dimensionless equation): a larger one conflicts with the equations before it.
inline constexpr double kRedundantConflictTolerance = 1e-6;

// The equations of model's constraints that depend linearly on the equations before them (in
// model order) at (at, q), by Gram-Schmidt on the rows of Phi_q, and removes them from the model
// (Model::KeepConstraintRows). Throws std::invalid_argument naming the constraint when a
// dependent equation conflicts (|Phi| above the tolerance) or when the rows left still do not
// have full rank.
std::vector<RedundantEquation> RemoveRedundantEquations(Model& model, const Instant& at, const Eigen::VectorXd& q);

}  // namespace ancf
