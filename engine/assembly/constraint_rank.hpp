// Detection of redundant or conflicting constraints: Phi_q must have full row rank at the
// configuration where an analysis starts, otherwise the multipliers are not unique and the
// KKT matrices are singular (docs/theory.md §5.4).
#pragma once

#include <Eigen/Core>

#include "engine/assembly/assembly.hpp"

namespace ancf {

// Relative rank threshold: a pivot of the column-pivoted QR of Phi_q^T below this fraction of
// the largest one counts as zero.
inline constexpr double kConstraintRankThreshold = 1e-10;

// Throws std::invalid_argument naming the first constraint (in model order) whose rows are
// linearly dependent on the rows of the constraints before it (or on its own rows).
void CheckConstraintRank(const Assembly& assembly, const Instant& at, const Eigen::VectorXd& q);

}  // namespace ancf
