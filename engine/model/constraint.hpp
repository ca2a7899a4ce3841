// The one interface behind which every joint and support kind lives (docs/theory.md §5.1).
// A constraint depends on a fixed list of global coordinates x = q[dofs()] and provides
//   Phi(x, t)                       size() equations, written as lengths where possible,
//   Phi_q = dPhi/dx                 a dense size() x dofs().size() block,
//   Phi_t                           (rheonomic constraints only),
//   (Phi_t)_x                       (a drive whose Phi_t depends on x),
//   gamma = -(Phi_q v)_q v - 2 Phi_qt v - Phi_tt   so that Phi_q a = gamma,
//   AddHessian: H += w d(Phi_q^T lambda)/dx      (zero for linear constraints).
// Rheonomic terms are multiplied by Instant::scale, the static load factor (1 in dynamics).
// A kind is its equations behind these virtual functions (the linear kinds are rows of the one
// LinearConstraint in constraints/); engine code never branches on the kind.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ancf {

// Where rheonomic terms are evaluated: time t [s] and load factor scale [-].
struct Instant {
  double t = 0.0;
  double scale = 1.0;
};

using VecRef = Eigen::Ref<Eigen::VectorXd>;
using ConstVecRef = Eigen::Ref<const Eigen::VectorXd>;
using MatRef = Eigen::Ref<Eigen::MatrixXd>;

// Largest number of coordinates and of equations of one constraint: four nodes, two full
// nodes' worth of equations. The assembly evaluates each constraint in buffers of this size on
// the stack, so that no evaluation allocates.
inline constexpr int kMaxConstraintDofs = 48;
inline constexpr int kMaxConstraintEquations = 24;

class Constraint {
 public:
  virtual ~Constraint() = default;

  // Kind name as used in model files and messages ("clamp", "spherical", ...).
  const std::string& kind() const { return kind_; }
  // Human description naming the nodes: "clamp at node 0".
  const std::string& Describe() const { return description_; }
  // Number of equations.
  int size() const { return size_; }
  // Global coordinates the constraint depends on (fixed, sorted as the implementation likes).
  const std::vector<int>& dofs() const { return dofs_; }
  // Nodes it refers to (for model validation).
  const std::vector<int>& nodes() const { return nodes_; }
  // True when Phi is linear in q (Phi_q independent of q, zero Hessian).
  virtual bool is_linear() const = 0;
  // True when Phi_t depends on q (a drive about a moving axis).
  virtual bool phi_t_depends_on_q() const { return false; }

  // phi = Phi(x, at); phi has size() entries.
  virtual void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const = 0;
  // G = Phi_q(x), size() x dofs().size(); G is overwritten completely.
  virtual void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const = 0;
  // phi_t = dPhi/dt; zero unless rheonomic.
  virtual void CalcPhiT(const ConstVecRef& x, const Instant& at, VecRef phi_t) const;
  // G_t = d(Phi_t)/dx, size() x dofs().size(), overwritten; zero unless phi_t_depends_on_q().
  virtual void CalcPhiTJacobian(const ConstVecRef& x, const Instant& at, MatRef G_t) const;
  // gamma = -(Phi_q xdot)_q xdot - 2 Phi_qt xdot - Phi_tt.
  virtual void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const = 0;
  // H += w d(Phi_q^T lambda)/dx, H is dofs().size() square; nothing for linear constraints.
  virtual void AddHessian(const ConstVecRef& x, const Instant& at, const ConstVecRef& lambda, double w, MatRef H) const;

 protected:
  // Throws std::invalid_argument when size or the number of dofs exceeds the limits above
  // (size 0 is a constraint whose equations were all removed as redundant).
  Constraint(std::string kind, std::string description, int size, std::vector<int> dofs, std::vector<int> nodes);

 private:
  std::string kind_;
  std::string description_;
  int size_;
  std::vector<int> dofs_;
  std::vector<int> nodes_;
};

// The equations rows (ascending, each in 0..size()-1) of constraint, the others removed (as
// redundant: their multipliers are zero). The kind and the coordinates stay; the description
// says which equations were removed.
std::unique_ptr<Constraint> SelectRows(std::unique_ptr<Constraint> constraint, std::vector<int> rows);

}  // namespace ancf
