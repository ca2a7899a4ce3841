// Assembly of a validated model into fixed sparse patterns (docs/theory.md §6.1–6.3): the DOF map
// (12 coordinates per node), the coordinate pattern qq (element blocks, nodal blocks, Hessian
// blocks of nonlinear constraints) and the constraint-Jacobian pattern G (m x n), with
// precomputed slot indices so that every evaluation scatters into the caller's values. It
// evaluates the pieces of the equations of motion (EquationOfMotion puts them together):
//   Q = Q_ext(t, q) + Q_f(t, q, v) - f_int(q) - f_damp(q, v)   (Q_f: the force elements),
//   H += wK (-dQ/dq) + wC (-dQ/dv) + wM M,
// Phi, Phi_q, Phi_t, gamma and the constraint Hessian; it keeps no mutable state.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/linalg/pattern.hpp"
#include "engine/model/constraint.hpp"
#include "engine/model/model.hpp"

namespace ancf {

class Assembly {
 public:
  // Validates the model (Model::Validate); the model must outlive the assembly. The element
  // loops use ResolvedElementThreads() threads (threads.hpp), with bitwise identical results for
  // every count.
  explicit Assembly(const Model& model);
  explicit Assembly(Model&&) = delete;

  const Model& model() const { return model_; }
  int num_q() const { return n_; }
  int num_lambda() const { return m_; }
  int threads() const { return threads_; }
  // Consecutive elements [begin, end), evaluated in order on one thread.
  struct ElementChunk {
    int begin;
    int end;
  };
  // Colour classes of element chunks (threads.hpp): no two chunks of one class share a node.
  const std::vector<std::vector<ElementChunk>>& element_colors() const { return colors_; }
  // First multiplier row of constraint c.
  int constraint_offset(int c) const { return constraint_offset_[static_cast<std::size_t>(c)]; }
  const CscPattern& qq_pattern() const { return qq_; }
  const CscPattern& g_pattern() const { return g_; }
  // The mass matrix values in qq_pattern() order (constant: ANCF elements and nodal masses).
  std::span<const double> mass_values() const { return mass_values_; }
  // y = M x, element by element from the 8 x 8 shape mass blocks (M_e = m_e (x) I3), then the
  // nodal masses (J (x) I3): the same
  // product as View(qq_pattern(), mass_values()) * x up to round-off, without streaming the
  // sparse values and indices, and bitwise identical for every thread count.
  void MultiplyMass(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const;

  // Q_ext: gravity, nodal forces, follower moments, distributed forces, each scaled by its time
  // function and by at.scale. Returns false when a loaded node frame is inverted (det [r_x r_y r_z] <= 0).
  bool CalcExternalForces(const Instant& at, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> Q) const;
  // Q = Q_ext + Q_f - f_int - f_damp. Returns false on a non-finite value, an inverted element
  // (det F <= 0 at a Gauss point) or an inverted loaded node frame.
  bool CalcForces(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                  Eigen::Ref<Eigen::VectorXd> Q) const;
  // kvals += wK (-dQ/dq) + wC (-dQ/dv) + wM M (load stiffness included). Returns false when an
  // element block is not finite or a loaded node frame is inverted (then kvals is incomplete).
  // kvals: values in qq_pattern() order, or a system's values through a block placing
  // qq_pattern() (BlockSystem::Placed), added to directly.
  bool AddTangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double wK, double wC,
                  double wM, const BlockValues& kvals) const;
  // kvals = the same sum, every entry of the coordinate pattern assigned (kvals need no zeroing
  // first): with wK != 0 bitwise the values of zeroing and AddTangent (each element run's first
  // writer assigns it, the slots no element writes are zeroed), with wK = 0 the mass assigned
  // first (AssignMass), then the rest added.
  bool SetTangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double wK, double wC,
                  double wM, const BlockValues& kvals) const;
  // kvals = wM M, every entry of the coordinate pattern assigned (kvals as for AddTangent): a
  // block that starts with the mass needs no zeroing.
  void AssignMass(double wM, const BlockValues& kvals) const;
  // kvals += w d(Phi_q^T lambda)/dq (kvals as for AddTangent).
  void AddConstraintHessian(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& lambda, double w,
                            const BlockValues& kvals) const;

  // Phi(q, at), Phi_t, and gamma = -(Phi_q v)_q v - 2 Phi_qt v - Phi_tt (m entries each).
  void CalcPhi(const Instant& at, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> phi) const;
  void CalcPhiT(const Instant& at, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> phi_t) const;
  void CalcGamma(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                 Eigen::Ref<Eigen::VectorXd> gamma) const;
  // gvals = Phi_q(q) in g_pattern() order (overwritten).
  void CalcConstraintJacobian(const Instant& at, const Eigen::VectorXd& q, std::span<double> gvals) const;

  // gq_vals = (Phi_q v + Phi_t)_q in g_pattern() order (overwritten): row i is
  // v^T d^2 Phi_i / dq^2 + d(Phi_t,i)/dq, zero for linear constraints without a drive.
  void CalcVelocityConstraintJacobian(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                      std::span<double> gq_vals) const;

  // Energies [J]: kinetic 1/2 v^T M v, elastic U(q) (elements and force elements' springs),
  // gravity potential -Q_g(t)^T q.
  double KineticEnergy(const Eigen::VectorXd& v) const;
  double StrainEnergy(const Eigen::VectorXd& q) const;
  double GravityPotential(const Instant& at, const Eigen::VectorXd& q) const;

 private:
  Vec24 Gather(const Eigen::VectorXd& q, int element) const;
  // Coordinates, equations and blocks of one constraint, on the stack (no member scratch: the
  // const methods are safe to call from several threads at once).
  using ConstraintVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxConstraintDofs, 1>;
  using ConstraintRows =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConstraintEquations, kMaxConstraintDofs>;
  using ConstraintSquare =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConstraintDofs, kMaxConstraintDofs>;
  // x = q[dofs()] of a constraint.
  static ConstraintVector GatherConstraint(const Constraint& c, const Eigen::VectorXd& q);
  using ForceVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxForceDofs, 1>;
  using ForceSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxForceDofs, kMaxForceDofs>;
  static void Gather(const std::vector<int>& dofs, const Eigen::VectorXd& q, ForceVector& x);
  // Q += the force elements' forces; false when one cannot be evaluated.
  bool AddForceElements(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                        Eigen::Ref<Eigen::VectorXd> Q) const;
  // kvals (+)= wM M over the whole coordinate pattern.
  void MassPass(double wM, const BlockValues& kvals, bool assign) const;
  // AddTangent, or SetTangent's wK != 0 case (assign).
  bool Tangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double wK, double wC, double wM,
               const BlockValues& kvals, bool assign) const;
  // kvals += H, or = H for the runs whose bit (a * 24 + j, as element_slots_) assign has set.
  void ScatterElement(int element, const Mat24& H, const BlockValues& kvals, std::uint64_t assign = 0) const;
  // Sum of fn(element) over one colour class, on threads_ threads when the class is large enough
  // (every chunk of a class writes its own entries).
  template <class Fn>
  int ForEachInClass(const std::vector<ElementChunk>& color, Fn&& fn) const;

  const Model& model_;
  int threads_ = 1;
  std::vector<std::vector<ElementChunk>> colors_;
  int n_ = 0;
  int m_ = 0;
  std::vector<int> constraint_offset_;
  CscPattern qq_;
  CscPattern g_;
  std::vector<double> mass_values_;
  // Slot of the first row of node block a in local column j of each element: node a's 12 rows are
  // consecutive in every column of the pattern, so local entry (12 a + i, j) is at base + i.
  std::vector<std::array<Index, 2 * kElementDofs>> element_slots_;  // [a * 24 + j]
  // Per element, the runs (bits as element_slots_) it writes first in the scatter order.
  std::vector<std::uint64_t> element_assigns_;
  // The slots [begin, end) of column col that no element writes.
  struct Unwritten {
    Index col;
    Index begin;
    Index end;
  };
  std::vector<Unwritten> unwritten_;
  std::vector<std::vector<Index>> constraint_g_slots_;  // column-major local order
  std::vector<std::vector<Index>> constraint_h_slots_;  // nonlinear constraints only
  std::vector<std::vector<Index>> force_slots_;         // column-major local order
  std::vector<std::array<Index, 81>> moment_slots_;     // slope block of each loaded node
  // A distributed force on one element: the line integrals over the loaded part of its axis,
  // w_k = int s_k dx (dead) or A_kl = int s_k c_l dx with c_l = sum_i f_i ds_l/dx_i (follower:
  // Q_k = sum_l A_kl X_l), before the time function and load factor.
  struct DistributedTerm {
    int load;
    int element;
    Vec8 w;
    Mat8 A;
  };
  std::vector<DistributedTerm> distributed_;
};

}  // namespace ancf
