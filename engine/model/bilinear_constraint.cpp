// Sums of dot products of nodal combinations (see bilinear_constraint.hpp).
#include "engine/model/bilinear_constraint.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

std::vector<int> DofsOf(const std::vector<int>& nodes) {
  std::vector<int> dofs;
  for (int node : nodes) {
    for (int i = 0; i < kNodeDofs; ++i) dofs.push_back(NodeDof(node, i));
  }
  return dofs;
}

bool Descending(const std::vector<int>& nodes) { return nodes.size() == 2 && nodes[1] < nodes[0]; }

// Nodes in ascending order, so that dofs() is sorted (the constructor then swaps the halves of
// every combination).
std::vector<int> Ascending(std::vector<int> nodes) {
  if (Descending(nodes)) std::swap(nodes[0], nodes[1]);
  return nodes;
}

}  // namespace

bool NodalCombination::is_constant() const {
  return std::all_of(alpha.begin(), alpha.end(), [](double a) { return a == 0.0; });
}

Vec3 NodalCombination::Value(const Eigen::Ref<const Eigen::VectorXd>& x) const { return constant + Rate(x); }

Vec3 NodalCombination::Rate(const Eigen::Ref<const Eigen::VectorXd>& v) const {
  Vec3 out = Vec3::Zero();
  const auto vectors = static_cast<std::size_t>(v.size() / 3);
  for (std::size_t k = 0; k < vectors && k < alpha.size(); ++k) {
    if (alpha[k] != 0.0) out += alpha[k] * v.segment<3>(3 * static_cast<Eigen::Index>(k));
  }
  return out;
}

BilinearConstraint::BilinearConstraint(std::string kind, std::string description, std::vector<int> nodes,
                                       std::vector<BilinearRow> rows, TimeFunction drive, double amplitude)
    : Constraint(std::move(kind), std::move(description), static_cast<int>(rows.size()), DofsOf(Ascending(nodes)),
                 Ascending(nodes)),
      vectors_(4 * static_cast<int>(nodes.size())),
      rows_(std::move(rows)),
      drive_(std::move(drive)),
      amplitude_(amplitude) {
  if (nodes.empty() || nodes.size() > 2 || (nodes.size() == 2 && nodes[0] == nodes[1])) {
    throw std::logic_error("BilinearConstraint: one node or two distinct nodes");
  }
  if (Descending(nodes)) {
    for (BilinearRow& row : rows_) {
      for (DotTerm& term : row.terms) {
        for (NodalCombination* y : {&term.a, &term.b}) {
          std::swap_ranges(y->alpha.begin(), y->alpha.begin() + 4, y->alpha.begin() + 4);
        }
      }
    }
  }
  for (const BilinearRow& row : rows_) {
    if (row.terms.empty() || (row.motion == RowMotion::kAngle && row.terms.size() != 2)) {
      throw std::logic_error("BilinearConstraint: a row needs terms, an angle row two");
    }
    for (const DotTerm& term : row.terms) {
      for (const NodalCombination* y : {&term.a, &term.b}) {
        for (int k = vectors_; k < 8; ++k) {
          if (y->alpha[static_cast<std::size_t>(k)] != 0.0) {
            throw std::logic_error("BilinearConstraint: a combination uses a node it does not have");
          }
        }
      }
      const bool bilinear = !term.a.is_constant() && !term.b.is_constant();
      linear_ = linear_ && !bilinear;
      // A coefficient that varies in time on a term that varies with x.
      if (row.motion == RowMotion::kAngle && !(term.a.is_constant() && term.b.is_constant())) {
        phi_t_depends_on_q_ = true;
      }
    }
  }
}

BilinearConstraint::Coefficients BilinearConstraint::CoefficientsOf(const BilinearRow& row, const Instant& at) const {
  Coefficients k;
  if (row.motion == RowMotion::kNone) return k;
  const double a = at.scale * amplitude_;
  const double f = a * drive_.Value(at.t), f_t = a * drive_.Rate(at.t), f_tt = a * drive_.Acceleration(at.t);
  if (row.motion == RowMotion::kOffset) {
    k.offset = -f;
    k.offset_t = -f_t;
    k.offset_tt = -f_tt;
    return k;
  }
  const double s = std::sin(f), c = std::cos(f);
  k.c = {-s, c};
  k.c_t = {-c * f_t, -s * f_t};
  k.c_tt = {s * f_t * f_t - c * f_tt, -c * f_t * f_t - s * f_tt};
  return k;
}

void BilinearConstraint::AddGradient(const DotTerm& term, const ConstVecRef& x, double scale, MatRef G, int row) const {
  const Vec3 a = term.a.Value(x), b = term.b.Value(x);
  for (int k = 0; k < vectors_; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    const double alpha = term.a.alpha[sk], beta = term.b.alpha[sk];
    if (alpha == 0.0 && beta == 0.0) continue;
    G.block<1, 3>(row, 3 * k) += (scale * term.weight) * (beta * a + alpha * b).transpose();
  }
}

void BilinearConstraint::CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const {
  for (int r = 0; r < size(); ++r) {
    const BilinearRow& row = rows_[static_cast<std::size_t>(r)];
    const Coefficients k = CoefficientsOf(row, at);
    double value = row.constant + k.offset;
    for (std::size_t m = 0; m < row.terms.size(); ++m) {
      const DotTerm& term = row.terms[m];
      value += k.c[std::min<std::size_t>(m, 1)] * term.weight * term.a.Value(x).dot(term.b.Value(x));
    }
    phi(r) = value;
  }
}

void BilinearConstraint::CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const {
  G.setZero();
  for (int r = 0; r < size(); ++r) {
    const BilinearRow& row = rows_[static_cast<std::size_t>(r)];
    const Coefficients k = CoefficientsOf(row, at);
    for (std::size_t m = 0; m < row.terms.size(); ++m)
      AddGradient(row.terms[m], x, k.c[std::min<std::size_t>(m, 1)], G, r);
  }
}

void BilinearConstraint::CalcPhiT(const ConstVecRef& x, const Instant& at, VecRef phi_t) const {
  for (int r = 0; r < size(); ++r) {
    const BilinearRow& row = rows_[static_cast<std::size_t>(r)];
    if (row.motion == RowMotion::kNone) {
      phi_t(r) = 0.0;
      continue;
    }
    const Coefficients k = CoefficientsOf(row, at);
    double value = k.offset_t;
    for (std::size_t m = 0; m < row.terms.size(); ++m) {
      const DotTerm& term = row.terms[m];
      if (row.motion == RowMotion::kAngle) value += k.c_t[m] * term.weight * term.a.Value(x).dot(term.b.Value(x));
    }
    phi_t(r) = value;
  }
}

void BilinearConstraint::CalcPhiTJacobian(const ConstVecRef& x, const Instant& at, MatRef G_t) const {
  G_t.setZero();
  for (int r = 0; r < size(); ++r) {
    const BilinearRow& row = rows_[static_cast<std::size_t>(r)];
    if (row.motion != RowMotion::kAngle) continue;
    const Coefficients k = CoefficientsOf(row, at);
    for (std::size_t m = 0; m < 2; ++m) AddGradient(row.terms[m], x, k.c_t[m], G_t, r);
  }
}

void BilinearConstraint::CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at,
                                   VecRef gamma) const {
  for (int r = 0; r < size(); ++r) {
    const BilinearRow& row = rows_[static_cast<std::size_t>(r)];
    const Coefficients k = CoefficientsOf(row, at);
    double value = -k.offset_tt;
    for (std::size_t m = 0; m < row.terms.size(); ++m) {
      const DotTerm& term = row.terms[m];
      const std::size_t i = std::min<std::size_t>(m, 1);
      value -= k.c[i] * term.weight * 2.0 * term.a.Rate(xdot).dot(term.b.Rate(xdot));
      if (row.motion == RowMotion::kAngle) {
        const Vec3 a = term.a.Value(x), b = term.b.Value(x);
        // d(a.b)/dx v = a . (B v) + b . (A v).
        value -= 2.0 * k.c_t[i] * term.weight * (a.dot(term.b.Rate(xdot)) + b.dot(term.a.Rate(xdot)));
        value -= k.c_tt[i] * term.weight * a.dot(b);
      }
    }
    gamma(r) = value;
  }
}

void BilinearConstraint::AddHessian(const ConstVecRef&, const Instant& at, const ConstVecRef& lambda, double w,
                                    MatRef H) const {
  if (linear_) return;
  for (int r = 0; r < size(); ++r) {
    const BilinearRow& row = rows_[static_cast<std::size_t>(r)];
    const Coefficients k = CoefficientsOf(row, at);
    for (std::size_t m = 0; m < row.terms.size(); ++m) {
      const DotTerm& term = row.terms[m];
      if (term.a.is_constant() || term.b.is_constant()) continue;
      const double scale = w * lambda(r) * k.c[std::min<std::size_t>(m, 1)] * term.weight;
      for (int i = 0; i < vectors_; ++i) {
        for (int j = 0; j < vectors_; ++j) {
          const auto si = static_cast<std::size_t>(i), sj = static_cast<std::size_t>(j);
          const double value = scale * (term.a.alpha[si] * term.b.alpha[sj] + term.b.alpha[si] * term.a.alpha[sj]);
          if (value != 0.0) H.block<3, 3>(3 * i, 3 * j).diagonal().array() += value;
        }
      }
    }
  }
}

}  // namespace ancf
