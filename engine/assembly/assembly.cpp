// Sparse assembly into fixed patterns (see assembly.hpp).
#include "engine/assembly/assembly.hpp"

#include <utility>

#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// Global coordinate of local element coordinate i (0..23): node A then node B.
int ElementDof(const ModelElement& e, int i) { return NodeDof(e.nodes[i / kNodeDofs], i % kNodeDofs); }

Vec9 NodeSlopes(const Eigen::VectorXd& q, int node) { return q.segment<9>(NodeDof(node, kSlopeX)); }

}  // namespace

Assembly::Assembly(const Model& model) : model_(model) {
  model_.Validate();
  n_ = model_.num_dofs();
  const auto& constraints = model_.constraints();
  for (const auto& c : constraints) {
    constraint_offset_.push_back(m_);
    m_ += c->size();
  }

  // Coordinate pattern: every node's 12 x 12 block, every element's 24 x 24 block, the
  // coordinate blocks of nonlinear constraints (their Hessians).
  std::vector<std::pair<Index, Index>> entries;
  for (int node = 0; node < model_.num_nodes(); ++node) {
    for (int i = 0; i < kNodeDofs; ++i) {
      for (int j = 0; j < kNodeDofs; ++j) entries.emplace_back(NodeDof(node, i), NodeDof(node, j));
    }
  }
  for (const ModelElement& e : model_.elements()) {
    for (int i = 0; i < kElementDofs; ++i) {
      for (int j = 0; j < kElementDofs; ++j) entries.emplace_back(ElementDof(e, i), ElementDof(e, j));
    }
  }
  for (const auto& c : constraints) {
    if (c->is_linear()) continue;
    for (int a : c->dofs()) {
      for (int b : c->dofs()) entries.emplace_back(a, b);
    }
  }
  qq_ = MakePattern(n_, n_, std::move(entries));

  // Constraint Jacobian pattern: each constraint's rows over its coordinates.
  entries.clear();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    for (int r = 0; r < constraints[c]->size(); ++r) {
      for (int dof : constraints[c]->dofs()) entries.emplace_back(constraint_offset_[c] + r, dof);
    }
  }
  g_ = MakePattern(m_, n_, std::move(entries));

  // Slots: where each local entry lands.
  element_slots_.resize(model_.elements().size());
  for (std::size_t el = 0; el < model_.elements().size(); ++el) {
    const ModelElement& e = model_.elements()[el];
    for (int j = 0; j < kElementDofs; ++j) {
      for (int i = 0; i < kElementDofs; ++i) element_slots_[el][kElementDofs * j + i] = qq_.Find(ElementDof(e, i), ElementDof(e, j));
    }
  }
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const Constraint& con = *constraints[c];
    const std::vector<int>& dofs = con.dofs();
    const int nd = static_cast<int>(dofs.size());
    std::vector<Index> gs;
    for (int j = 0; j < nd; ++j) {
      for (int r = 0; r < con.size(); ++r) gs.push_back(g_.Find(constraint_offset_[c] + r, dofs[j]));
    }
    constraint_g_slots_.push_back(std::move(gs));
    std::vector<Index> hs;
    if (!con.is_linear()) {
      for (int j = 0; j < nd; ++j) {
        for (int i = 0; i < nd; ++i) hs.push_back(qq_.Find(dofs[i], dofs[j]));
      }
    }
    constraint_h_slots_.push_back(std::move(hs));
    scratch_x_.emplace_back(nd);
    scratch_v_.emplace_back(nd);
    scratch_phi_.emplace_back(con.size());
    scratch_lambda_.emplace_back(con.size());
    scratch_g_.emplace_back(con.size(), nd);
    scratch_h_.emplace_back(nd, nd);
  }
  for (const NodalMoment& load : model_.moments()) {
    std::array<Index, 81> slots;
    for (int j = 0; j < 9; ++j) {
      for (int i = 0; i < 9; ++i) slots[9 * j + i] = qq_.Find(NodeDof(load.node, kSlopeX + i), NodeDof(load.node, kSlopeX + j));
    }
    moment_slots_.push_back(slots);
  }

  // Mass matrix, constant.
  mass_values_.assign(static_cast<std::size_t>(qq_.nnz()), 0.0);
  Mat24 M;
  for (std::size_t el = 0; el < model_.elements().size(); ++el) {
    model_.elements()[el].element.CalcMass(M);
    ScatterElement(static_cast<int>(el), M, mass_values_);
  }
}

Vec24 Assembly::Gather(const Eigen::VectorXd& q, int element) const {
  const ModelElement& e = model_.elements()[static_cast<std::size_t>(element)];
  Vec24 local;
  local.head<12>() = q.segment<12>(NodeDof(e.nodes[0], 0));
  local.tail<12>() = q.segment<12>(NodeDof(e.nodes[1], 0));
  return local;
}

void Assembly::ScatterElement(int element, const Mat24& H, std::span<double> kvals) const {
  const auto& slots = element_slots_[static_cast<std::size_t>(element)];
  const double* h = H.data();
  for (int k = 0; k < kElementDofs * kElementDofs; ++k) kvals[slots[k]] += h[k];
}

bool Assembly::CalcExternalForces(const Instant& at, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> Q) const {
  Q.setZero();
  // Gravity: (int rho s dV) (x) g per element.
  for (const GravityLoad& load : model_.gravity()) {
    const Vec3 g = at.scale * load.f.Value(at.t) * load.g;
    for (const ModelElement& e : model_.elements()) {
      const Vec8& shape = e.element.gravity_shape();
      for (int k = 0; k < kShapeFunctions; ++k) {
        Q.segment<3>(NodeDof(e.nodes[k / 4], 3 * (k % 4))) += shape(k) * g;
      }
    }
  }
  // Dead nodal forces on positions.
  for (const NodalForce& load : model_.forces()) {
    Q.segment<3>(NodeDof(load.node, kPosition)) += at.scale * load.f.Value(at.t) * load.force;
  }
  // Follower moments on slopes.
  bool ok = true;
  for (const NodalMoment& load : model_.moments()) {
    Vec9 Qm;
    if (!CalcFollowerMomentForce(NodeSlopes(q, load.node), at.scale * load.f.Value(at.t) * load.moment, Qm)) {
      ok = false;
      continue;
    }
    Q.segment<9>(NodeDof(load.node, kSlopeX)) += Qm;
  }
  return ok;
}

bool Assembly::CalcForces(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                          Eigen::Ref<Eigen::VectorXd> Q) const {
  bool ok = CalcExternalForces(at, q, Q);
  // Internal (elastic + damping) forces, subtracted; an inverted element (det F <= 0 at a
  // Gauss point) makes the evaluation fail so that a solver cuts its step.
  Vec24 f;
  for (std::size_t el = 0; el < model_.elements().size(); ++el) {
    const ModelElement& e = model_.elements()[el];
    const Vec24 qe = Gather(q, static_cast<int>(el));
    if (!(e.element.CalcForce(qe, Gather(v, static_cast<int>(el)), f) > 0.0)) ok = false;
    Q.segment<12>(NodeDof(e.nodes[0], 0)) -= f.head<12>();
    Q.segment<12>(NodeDof(e.nodes[1], 0)) -= f.tail<12>();
  }
  return ok && Q.allFinite();
}

bool Assembly::AddTangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double wK,
                          double wC, double wM, std::span<double> kvals) const {
  // Elements: wK df/dq + wC df/dv (f_int + f_damp = -Q_int).
  if (wK != 0.0 || wC != 0.0) {
    Mat24 H;
    for (std::size_t el = 0; el < model_.elements().size(); ++el) {
      H.setZero();
      model_.elements()[el].element.AddTangent(Gather(q, static_cast<int>(el)), Gather(v, static_cast<int>(el)), wK,
                                               wC, H);
      ScatterElement(static_cast<int>(el), H, kvals);
    }
  }
  // Mass.
  if (wM != 0.0) {
    for (std::size_t k = 0; k < mass_values_.size(); ++k) kvals[k] += wM * mass_values_[k];
  }
  // Load stiffness of follower moments: -dQ/dq.
  bool ok = true;
  if (wK != 0.0) {
    for (std::size_t i = 0; i < model_.moments().size(); ++i) {
      const NodalMoment& load = model_.moments()[i];
      Mat9 dQ;
      if (!CalcFollowerMomentJacobian(NodeSlopes(q, load.node), at.scale * load.f.Value(at.t) * load.moment, dQ)) {
        ok = false;
        continue;
      }
      for (int k = 0; k < 81; ++k) kvals[moment_slots_[i][k]] -= wK * dQ.data()[k];
    }
  }
  return ok;
}

void Assembly::AddConstraintHessian(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& lambda,
                                    double w, std::span<double> kvals) const {
  (void)at;
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const Constraint& con = *constraints[c];
    if (con.is_linear()) continue;
    const std::vector<int>& dofs = con.dofs();
    for (std::size_t i = 0; i < dofs.size(); ++i) scratch_x_[c](static_cast<Index>(i)) = q(dofs[i]);
    scratch_lambda_[c] = lambda.segment(constraint_offset_[c], con.size());
    scratch_h_[c].setZero();
    con.AddHessian(scratch_x_[c], scratch_lambda_[c], w, scratch_h_[c]);
    const double* h = scratch_h_[c].data();
    for (std::size_t k = 0; k < constraint_h_slots_[c].size(); ++k) kvals[constraint_h_slots_[c][k]] += h[k];
  }
}

void Assembly::CalcPhi(const Instant& at, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> phi) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const std::vector<int>& dofs = constraints[c]->dofs();
    for (std::size_t i = 0; i < dofs.size(); ++i) scratch_x_[c](static_cast<Index>(i)) = q(dofs[i]);
    constraints[c]->CalcPhi(scratch_x_[c], at, scratch_phi_[c]);
    phi.segment(constraint_offset_[c], constraints[c]->size()) = scratch_phi_[c];
  }
}

void Assembly::CalcPhiT(const Instant& at, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> phi_t) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const std::vector<int>& dofs = constraints[c]->dofs();
    for (std::size_t i = 0; i < dofs.size(); ++i) scratch_x_[c](static_cast<Index>(i)) = q(dofs[i]);
    constraints[c]->CalcPhiT(scratch_x_[c], at, scratch_phi_[c]);
    phi_t.segment(constraint_offset_[c], constraints[c]->size()) = scratch_phi_[c];
  }
}

void Assembly::CalcGamma(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                         Eigen::Ref<Eigen::VectorXd> gamma) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const std::vector<int>& dofs = constraints[c]->dofs();
    for (std::size_t i = 0; i < dofs.size(); ++i) {
      scratch_x_[c](static_cast<Index>(i)) = q(dofs[i]);
      scratch_v_[c](static_cast<Index>(i)) = v(dofs[i]);
    }
    constraints[c]->CalcGamma(scratch_x_[c], scratch_v_[c], at, scratch_phi_[c]);
    gamma.segment(constraint_offset_[c], constraints[c]->size()) = scratch_phi_[c];
  }
}

void Assembly::CalcConstraintJacobian(const Instant& at, const Eigen::VectorXd& q, std::span<double> gvals) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const std::vector<int>& dofs = constraints[c]->dofs();
    for (std::size_t i = 0; i < dofs.size(); ++i) scratch_x_[c](static_cast<Index>(i)) = q(dofs[i]);
    constraints[c]->CalcJacobian(scratch_x_[c], at, scratch_g_[c]);
    const double* g = scratch_g_[c].data();
    for (std::size_t k = 0; k < constraint_g_slots_[c].size(); ++k) gvals[constraint_g_slots_[c][k]] = g[k];
  }
}

void Assembly::CalcVelocityConstraintJacobian(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                              std::span<double> gq_vals) const {
  (void)at;
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const Constraint& con = *constraints[c];
    const std::vector<Index>& slots = constraint_g_slots_[c];
    if (con.is_linear()) {
      for (Index slot : slots) gq_vals[slot] = 0.0;
      continue;
    }
    // Row i of (G v)_q is (H_i v)^T with H_i the Hessian of Phi_i (AddHessian with lambda = e_i).
    const std::vector<int>& dofs = con.dofs();
    for (std::size_t i = 0; i < dofs.size(); ++i) {
      scratch_x_[c](static_cast<Index>(i)) = q(dofs[i]);
      scratch_v_[c](static_cast<Index>(i)) = v(dofs[i]);
    }
    for (int row = 0; row < con.size(); ++row) {
      scratch_lambda_[c].setZero();
      scratch_lambda_[c](row) = 1.0;
      scratch_h_[c].setZero();
      con.AddHessian(scratch_x_[c], scratch_lambda_[c], 1.0, scratch_h_[c]);
      scratch_g_[c].row(row) = (scratch_h_[c] * scratch_v_[c]).transpose();
    }
    const double* g = scratch_g_[c].data();
    for (std::size_t k = 0; k < slots.size(); ++k) gq_vals[slots[k]] = g[k];
  }
}

double Assembly::KineticEnergy(const Eigen::VectorXd& v) const {
  return 0.5 * v.dot(View(qq_, mass_values_) * v);
}

double Assembly::StrainEnergy(const Eigen::VectorXd& q) const {
  double U = 0.0;
  for (std::size_t el = 0; el < model_.elements().size(); ++el) {
    U += model_.elements()[el].element.StrainEnergy(Gather(q, static_cast<int>(el)));
  }
  return U;
}

double Assembly::GravityPotential(const Instant& at, const Eigen::VectorXd& q) const {
  double V = 0.0;
  for (const GravityLoad& load : model_.gravity()) {
    const Vec3 g = at.scale * load.f.Value(at.t) * load.g;
    for (const ModelElement& e : model_.elements()) {
      const Vec8& shape = e.element.gravity_shape();
      for (int k = 0; k < kShapeFunctions; ++k) V -= shape(k) * g.dot(q.segment<3>(NodeDof(e.nodes[k / 4], 3 * (k % 4))));
    }
  }
  return V;
}

}  // namespace ancf
