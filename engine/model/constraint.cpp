// Defaults of the constraint interface: scleronomic (Phi_t = 0), linear (no Hessian).
#include "engine/model/constraint.hpp"

#include <stdexcept>
#include <utility>

namespace ancf {

Constraint::Constraint(std::string kind, std::string description, int size, std::vector<int> dofs,
                       std::vector<int> nodes)
    : kind_(std::move(kind)),
      description_(std::move(description)),
      size_(size),
      dofs_(std::move(dofs)),
      nodes_(std::move(nodes)) {
  if (size_ < 1 || size_ > kMaxConstraintEquations || dofs_.empty() ||
      static_cast<int>(dofs_.size()) > kMaxConstraintDofs) {
    throw std::invalid_argument(description_ + ": " + std::to_string(size_) + " equations on " +
                                std::to_string(dofs_.size()) + " coordinates, must be 1.." +
                                std::to_string(kMaxConstraintEquations) + " on 1.." +
                                std::to_string(kMaxConstraintDofs));
  }
}

void Constraint::CalcPhiT(const ConstVecRef&, const Instant&, VecRef phi_t) const { phi_t.setZero(); }

void Constraint::CalcPhiTJacobian(const ConstVecRef&, const Instant&, MatRef G_t) const { G_t.setZero(); }

void Constraint::AddHessian(const ConstVecRef&, const Instant&, const ConstVecRef&, double, MatRef) const {}

}  // namespace ancf
