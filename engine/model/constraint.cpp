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
  if (size_ < 0 || size_ > kMaxConstraintEquations || dofs_.empty() ||
      static_cast<int>(dofs_.size()) > kMaxConstraintDofs) {
    throw std::invalid_argument(description_ + ": " + std::to_string(size_) + " equations on " +
                                std::to_string(dofs_.size()) + " coordinates, must be 0.." +
                                std::to_string(kMaxConstraintEquations) + " on 1.." +
                                std::to_string(kMaxConstraintDofs));
  }
}

void Constraint::CalcPhiT(const ConstVecRef&, const Instant&, VecRef phi_t) const { phi_t.setZero(); }

void Constraint::CalcPhiTJacobian(const ConstVecRef&, const Instant&, MatRef G_t) const { G_t.setZero(); }

void Constraint::AddHessian(const ConstVecRef&, const Instant&, const ConstVecRef&, double, MatRef) const {}

namespace {

class RowSubset final : public Constraint {
 public:
  RowSubset(std::unique_ptr<Constraint> inner, std::vector<int> rows, std::string description)
      : Constraint(inner->kind(), std::move(description), static_cast<int>(rows.size()), inner->dofs(), inner->nodes()),
        inner_(std::move(inner)),
        rows_(std::move(rows)) {}

  bool is_linear() const override { return inner_->is_linear(); }
  bool phi_t_depends_on_q() const override { return inner_->phi_t_depends_on_q(); }
  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override {
    Vector all(inner_->size());
    inner_->CalcPhi(x, at, all);
    Select(all, phi);
  }
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override {
    Rows all(inner_->size(), static_cast<Eigen::Index>(dofs().size()));
    inner_->CalcJacobian(x, at, all);
    Select(all, G);
  }
  void CalcPhiT(const ConstVecRef& x, const Instant& at, VecRef phi_t) const override {
    Vector all(inner_->size());
    inner_->CalcPhiT(x, at, all);
    Select(all, phi_t);
  }
  void CalcPhiTJacobian(const ConstVecRef& x, const Instant& at, MatRef G_t) const override {
    Rows all(inner_->size(), static_cast<Eigen::Index>(dofs().size()));
    inner_->CalcPhiTJacobian(x, at, all);
    Select(all, G_t);
  }
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override {
    Vector all(inner_->size());
    inner_->CalcGamma(x, xdot, at, all);
    Select(all, gamma);
  }
  void AddHessian(const ConstVecRef& x, const Instant& at, const ConstVecRef& lambda, double w,
                  MatRef H) const override {
    // The removed equations' multipliers are zero.
    Vector all = Vector::Zero(inner_->size());
    for (std::size_t r = 0; r < rows_.size(); ++r) all(rows_[r]) = lambda(static_cast<Eigen::Index>(r));
    inner_->AddHessian(x, at, all, w, H);
  }

 private:
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxConstraintEquations, 1>;
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConstraintEquations, kMaxConstraintDofs>;
  // The kept rows of all (a vector or a matrix of the inner constraint's rows) into out.
  template <class All, class Out>
  void Select(const All& all, Out& out) const {
    for (std::size_t r = 0; r < rows_.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = all.row(rows_[r]);
  }

  std::unique_ptr<Constraint> inner_;
  std::vector<int> rows_;
};

}  // namespace

std::unique_ptr<Constraint> SelectRows(std::unique_ptr<Constraint> constraint, std::vector<int> rows) {
  std::string removed;
  for (int r = 0, k = 0; r < constraint->size(); ++r) {
    if (k < static_cast<int>(rows.size()) && rows[static_cast<std::size_t>(k)] == r) {
      ++k;
      continue;
    }
    removed += (removed.empty() ? "" : ", ") + std::to_string(r);
  }
  if (removed.empty()) return constraint;
  std::string description = constraint->Describe() + " (redundant equations " + removed + " removed)";
  return std::make_unique<RowSubset>(std::move(constraint), std::move(rows), std::move(description));
}

}  // namespace ancf
