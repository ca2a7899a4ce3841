// A constraint whose equations are sums of dot products of affine combinations of nodal vectors
// (docs/theory.md §5.3), the form of every joint between bodies and of a rigid body's rigidity:
//   Phi_r = sum_m c_m(t) w_m a_m(x) . b_m(x) + k_r - [s A f(t)],
//   a(x) = sum_k alpha_k X_k + a_0,   X_k = x[3k .. 3k + 2] (r, r_x, r_y, r_z of each node),
// with constant weights w_m and coefficients c_m = 1, or (-sin theta, cos theta) of the drive
// angle theta = s A f(t) on an angle row; [s A f(t)] appears on an offset row only (s: the load
// factor Instant::scale). A marker point p = r + o_1 r_x + o_2 r_y + o_3 r_z and a body direction
// d = d_1 r_x + d_2 r_y + d_3 r_z are such combinations, and so is a ground point or direction
// (alpha = 0). Everything below follows in closed form:
//   dPhi_r/dX_k = sum_m c_m w_m (beta_k a_m + alpha_k b_m),
//   d^2 Phi_r/dX_k dX_l = sum_m c_m w_m (alpha_k beta_l + beta_k alpha_l) I3,
//   Phi_t = sum_m c_m' w_m a.b - [s A f'],   its x-derivative (a drive's Phi_t depends on x),
//   gamma = -sum_m w_m (2 c_m (A v).(B v) + 2 c_m' d(a.b)/dx v + c_m'' a.b) + [s A f''],
// where A v = sum_k alpha_k V_k.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/base/types.hpp"
#include "engine/model/constraint.hpp"
#include "engine/model/time_function.hpp"

namespace ancf {

// y(x) = sum_k alpha[k] X_k + constant; alpha[0..3] act on the first node's vectors, alpha[4..7]
// on the second's.
struct NodalCombination {
  std::array<double, 8> alpha{};
  Vec3 constant = Vec3::Zero();
  bool is_constant() const;
  // y(x) and the rate y(v) (without the constant); x, v: the nodes' coordinates (12 per node).
  Vec3 Value(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Vec3 Rate(const Eigen::Ref<const Eigen::VectorXd>& v) const;
};

// weight * a(x) . b(x).
struct DotTerm {
  double weight = 1.0;
  NodalCombination a, b;
};

// How a row depends on time.
enum class RowMotion {
  kNone,    // Phi = sum of terms + constant
  kAngle,   // terms 0 and 1 times -sin(theta), cos(theta), theta = s A f(t) [rad]
  kOffset,  // Phi = sum of terms + constant - s A f(t)
};

struct BilinearRow {
  std::vector<DotTerm> terms;  // at least one; an angle row has exactly two
  double constant = 0.0;
  RowMotion motion = RowMotion::kNone;
};

class BilinearConstraint final : public Constraint {
 public:
  // nodes: one node or two distinct ones, alpha[0..3] of every combination belonging to
  // nodes[0]; drive: the time function f and amplitude A of the rows with a motion. Rows that do
  // not fit (no terms, an angle row without two terms, more rows than kMaxConstraintEquations)
  // are a std::logic_error: the factories build them.
  BilinearConstraint(std::string kind, std::string description, std::vector<int> nodes, std::vector<BilinearRow> rows,
                     TimeFunction drive = {}, double amplitude = 0.0);

  bool is_linear() const override { return linear_; }
  bool phi_t_depends_on_q() const override { return phi_t_depends_on_q_; }
  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcPhiT(const ConstVecRef& x, const Instant& at, VecRef phi_t) const override;
  void CalcPhiTJacobian(const ConstVecRef& x, const Instant& at, MatRef G_t) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;
  void AddHessian(const ConstVecRef& x, const Instant& at, const ConstVecRef& lambda, double w,
                  MatRef H) const override;

  const std::vector<BilinearRow>& rows() const { return rows_; }

 private:
  // Coefficients c_m of a row's terms and their first two time derivatives.
  struct Coefficients {
    std::array<double, 2> c{1.0, 1.0}, c_t{0.0, 0.0}, c_tt{0.0, 0.0};
    double offset = 0.0, offset_t = 0.0, offset_tt = 0.0;  // the -s A f(t) of an offset row
  };
  Coefficients CoefficientsOf(const BilinearRow& row, const Instant& at) const;
  // G_row += scale * d(a.b)/dx.
  void AddGradient(const DotTerm& term, const ConstVecRef& x, double scale, MatRef G, int row) const;

  int vectors_;  // nodal vectors in x: 4 per node
  std::vector<BilinearRow> rows_;
  TimeFunction drive_;
  double amplitude_;
  bool linear_ = true;
  bool phi_t_depends_on_q_ = false;
};

}  // namespace ancf
