// Sparse assembly into fixed patterns (see assembly.hpp).
#include "engine/assembly/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>

#include "engine/assembly/threads.hpp"
#include "engine/element/quadrature.hpp"
#include "engine/element/shape_functions.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// Global coordinate of local element coordinate i (0..23): node A then node B.
int ElementDof(const ModelElement& e, int i) { return NodeDof(e.nodes[i / kNodeDofs], i % kNodeDofs); }

Vec9 NodeSlopes(const Eigen::VectorXd& q, int node) { return q.segment<9>(NodeDof(node, kSlopeX)); }

}  // namespace

Assembly::Assembly(const Model& model) : model_(model), threads_(ResolvedElementThreads()) {
  model_.Validate();
  // Chunks of consecutive elements; greedy colouring: each chunk takes the smallest class none of
  // its nodes' chunks has.
  {
    const int num_elements = static_cast<int>(model_.elements().size());
    std::vector<std::vector<int>> node_colors(static_cast<std::size_t>(model_.num_nodes()));
    for (int begin = 0; begin < num_elements; begin += kChunkElements) {
      const ElementChunk chunk{begin, std::min(begin + kChunkElements, num_elements)};
      const auto used = [&](int c) {
        for (int el = chunk.begin; el < chunk.end; ++el) {
          for (int node : model_.elements()[static_cast<std::size_t>(el)].nodes) {
            const auto& nc = node_colors[static_cast<std::size_t>(node)];
            if (std::find(nc.begin(), nc.end(), c) != nc.end()) return true;
          }
        }
        return false;
      };
      int color = 0;
      while (used(color)) ++color;
      if (color == static_cast<int>(colors_.size())) colors_.emplace_back();
      colors_[static_cast<std::size_t>(color)].push_back(chunk);
      for (int el = chunk.begin; el < chunk.end; ++el) {
        for (int node : model_.elements()[static_cast<std::size_t>(el)].nodes) {
          auto& nc = node_colors[static_cast<std::size_t>(node)];
          if (std::find(nc.begin(), nc.end(), color) == nc.end()) nc.push_back(color);
        }
      }
    }
  }
  n_ = model_.num_dofs();
  const auto& constraints = model_.constraints();
  for (const auto& c : constraints) {
    constraint_offset_.push_back(m_);
    m_ += c->size();
  }

  // Coordinate pattern: every node's 12 x 12 block, every element's 24 x 24 block, the
  // coordinate blocks of nonlinear constraints (their Hessians).
  std::vector<std::pair<Index, Index>> entries;
  {
    std::size_t count = static_cast<std::size_t>(model_.num_nodes()) * kNodeDofs * kNodeDofs +
                        model_.elements().size() * kElementDofs * kElementDofs;
    for (const auto& c : constraints) {
      if (!c->is_linear()) count += c->dofs().size() * c->dofs().size();
    }
    for (const auto& f : model_.force_elements()) count += f->dofs().size() * f->dofs().size();
    entries.reserve(count);
  }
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
  for (const auto& f : model_.force_elements()) {
    for (int a : f->dofs()) {
      for (int b : f->dofs()) entries.emplace_back(a, b);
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
      for (int a = 0; a < 2; ++a) {
        const Index base = qq_.Find(ElementDof(e, kNodeDofs * a), ElementDof(e, j));
        for (int i = 1; i < kNodeDofs; ++i) {
          if (qq_.Find(ElementDof(e, kNodeDofs * a + i), ElementDof(e, j)) != base + i) {
            throw std::logic_error("assembly: node rows not consecutive in the coordinate pattern");
          }
        }
        element_slots_[el][static_cast<std::size_t>(kElementDofs * a + j)] = base;
      }
    }
  }
  // The first writer of each element run in the scatter order (the colour classes in order, each
  // chunk's elements in order; chunks of one class share no node, so their order does not
  // matter, nor the order of an element's own runs, which are distinct slots), and the
  // coordinate slots no element writes.
  {
    std::vector<char> written(static_cast<std::size_t>(qq_.nnz()), 0);
    element_assigns_.assign(model_.elements().size(), 0);
    for (const std::vector<ElementChunk>& color : colors_) {
      for (const ElementChunk& chunk : color) {
        for (int el = chunk.begin; el < chunk.end; ++el) {
          for (int j = 0; j < kElementDofs; ++j) {
            for (int a = 0; a < 2; ++a) {
              const auto run = static_cast<std::size_t>(kElementDofs * a + j);
              const auto base = static_cast<std::size_t>(element_slots_[static_cast<std::size_t>(el)][run]);
              if (written[base]) continue;
              element_assigns_[static_cast<std::size_t>(el)] |= std::uint64_t{1} << run;
              std::fill_n(written.begin() + static_cast<std::ptrdiff_t>(base), kNodeDofs, 1);
            }
          }
        }
      }
    }
    for (Index c = 0; c < qq_.cols; ++c) {
      for (Index k = qq_.colptr[c]; k < qq_.colptr[c + 1]; ++k) {
        if (written[static_cast<std::size_t>(k)]) continue;
        if (!unwritten_.empty() && unwritten_.back().col == c && unwritten_.back().end == k) {
          ++unwritten_.back().end;
        } else {
          unwritten_.push_back({c, k, k + 1});
        }
      }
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
  }
  for (const auto& f : model_.force_elements()) {
    std::vector<Index> slots;
    for (int b : f->dofs()) {
      for (int a : f->dofs()) slots.push_back(qq_.Find(a, b));
    }
    force_slots_.push_back(std::move(slots));
  }
  for (const NodalMoment& load : model_.moments()) {
    std::array<Index, 81> slots;
    for (int j = 0; j < 9; ++j) {
      for (int i = 0; i < 9; ++i)
        slots[9 * j + i] = qq_.Find(NodeDof(load.node, kSlopeX + i), NodeDof(load.node, kSlopeX + j));
    }
    moment_slots_.push_back(slots);
  }

  // Distributed forces: the line integrals of each loaded element, by its own axial Gauss rule on
  // the loaded part of its axis, at least 3 points (exact for the cubic shape functions times the
  // quadratic slopes of a follower load).
  for (std::size_t l = 0; l < model_.distributed_forces().size(); ++l) {
    const DistributedForce& load = model_.distributed_forces()[l];
    const Body& body = model_.bodies()[static_cast<std::size_t>(load.body)];
    const double s1 = load.s1 < 0.0 ? body.spec.length : load.s1;
    for (std::size_t k = 0; k < body.elements.size(); ++k) {
      const double x0 = body.arc[k], element_length = body.arc[k + 1] - x0;
      const double a = std::max(load.s0, x0), b = std::min(s1, body.arc[k + 1]);
      if (!(b > a)) continue;
      const int el = body.elements[k];
      const BeamElement& element = model_.elements()[static_cast<std::size_t>(el)].element;
      const GaussRule1D rule = GaussLegendre(std::max(3, element.quadrature().nx));
      DistributedTerm term{static_cast<int>(l), el, Vec8::Zero(), Mat8::Zero()};
      for (std::size_t g = 0; g < rule.points.size(); ++g) {
        const double x = 0.5 * (a + b) + 0.5 * (b - a) * rule.points[g], weight = 0.5 * (b - a) * rule.weights[g];
        const double xi = (x - x0) / element_length;
        const Section& section = element.section();
        const ShapeAt shape = EvalShape(element.taper(), element.length(), section, xi, 0.0, 0.0);
        if (load.follower) {
          // The gradients on the axis from the parametric derivatives: d/dx = (1/l) d/dxi,
          // d/dy = (1/a) d/deta, d/dz = (1/b) d/dzeta with the section's sides at xi.
          const Vec3 f(load.force.x() / element.length(), load.force.y() / section.a(xi),
                       load.force.z() / section.b(xi));
          term.A += weight * shape.s * (shape.ds * f).transpose();
        } else {
          term.w += weight * shape.s;
        }
      }
      distributed_.push_back(term);
    }
  }

  // Mass matrix, constant.
  mass_values_.assign(static_cast<std::size_t>(qq_.nnz()), 0.0);
  Mat24 M;
  for (std::size_t el = 0; el < model_.elements().size(); ++el) {
    model_.elements()[el].element.CalcMass(M);
    ScatterElement(static_cast<int>(el), M, mass_values_);
  }
  // Nodal masses: J (x) I3 on the node's block.
  for (const NodalMass& nodal : model_.nodal_masses()) {
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        if (nodal.J(a, b) == 0.0) continue;
        for (int i = 0; i < 3; ++i) {
          mass_values_[static_cast<std::size_t>(
              qq_.Find(NodeDof(nodal.node, 3 * a + i), NodeDof(nodal.node, 3 * b + i)))] += nodal.J(a, b);
        }
      }
    }
  }
}

Vec24 Assembly::Gather(const Eigen::VectorXd& q, int element) const {
  const ModelElement& e = model_.elements()[static_cast<std::size_t>(element)];
  Vec24 local;
  local.head<12>() = q.segment<12>(NodeDof(e.nodes[0], 0));
  local.tail<12>() = q.segment<12>(NodeDof(e.nodes[1], 0));
  return local;
}

void Assembly::Gather(const std::vector<int>& dofs, const Eigen::VectorXd& q, ForceVector& x) {
  for (std::size_t i = 0; i < dofs.size(); ++i) x(static_cast<Index>(i)) = q(dofs[i]);
}

Assembly::ConstraintVector Assembly::GatherConstraint(const Constraint& c, const Eigen::VectorXd& q) {
  const std::vector<int>& dofs = c.dofs();
  ConstraintVector x(static_cast<Index>(dofs.size()));
  for (std::size_t i = 0; i < dofs.size(); ++i) x(static_cast<Index>(i)) = q(dofs[i]);
  return x;
}

template <class Fn>
int Assembly::ForEachInClass(const std::vector<ElementChunk>& color, Fn&& fn) const {
  const int chunks = static_cast<int>(color.size());
  int elements = 0;
  for (const ElementChunk& chunk : color) elements += chunk.end - chunk.begin;
  const auto run = [&](const ElementChunk& chunk) {
    int sum = 0;
    for (int el = chunk.begin; el < chunk.end; ++el) sum += fn(el);
    return sum;
  };
  int sum = 0;
  if (threads_ > 1 && elements >= kMinParallelElements) {
#ifdef _OPENMP
#pragma omp parallel for num_threads(threads_) reduction(+ : sum) schedule(static)
#endif
    for (int i = 0; i < chunks; ++i) sum += run(color[static_cast<std::size_t>(i)]);
  } else {
    // On the calling thread without entering an OpenMP region (which allocates).
    for (const ElementChunk& chunk : color) sum += run(chunk);
  }
  return sum;
}

void Assembly::ScatterElement(int element, const Mat24& H, const BlockValues& kvals, std::uint64_t assign) const {
  const auto& base = element_slots_[static_cast<std::size_t>(element)];
  const ModelElement& e = model_.elements()[static_cast<std::size_t>(element)];
  for (int j = 0; j < kElementDofs; ++j) {
    double* column = kvals.column(ElementDof(e, j));
    for (int a = 0; a < 2; ++a) {
      const auto run = static_cast<std::size_t>(kElementDofs * a + j);
      double* out = column + base[run];
      const double* in = H.data() + kElementDofs * j + kNodeDofs * a;
      if ((assign >> run) & 1) {
        for (int i = 0; i < kNodeDofs; ++i) out[i] = in[i];
      } else {
        for (int i = 0; i < kNodeDofs; ++i) out[i] += in[i];
      }
    }
  }
}

void Assembly::MultiplyMass(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const {
  y.setZero();
  for (const std::vector<ElementChunk>& color : colors_) {
    ForEachInClass(color, [&](int el) {
      const ModelElement& e = model_.elements()[static_cast<std::size_t>(el)];
      // Column k of X is nodal vector k of the element; Y = X m_e (m_e symmetric).
      Eigen::Matrix<double, 3, 8> X;
      X.leftCols<4>() = x.segment<12>(NodeDof(e.nodes[0], 0)).reshaped(3, 4);
      X.rightCols<4>() = x.segment<12>(NodeDof(e.nodes[1], 0)).reshaped(3, 4);
      const Eigen::Matrix<double, 3, 8> Y = X * e.element.mass_block();
      y.segment<12>(NodeDof(e.nodes[0], 0)) += Y.leftCols<4>().reshaped();
      y.segment<12>(NodeDof(e.nodes[1], 0)) += Y.rightCols<4>().reshaped();
      return 0;
    });
  }
  for (const NodalMass& nodal : model_.nodal_masses()) {
    const Eigen::Matrix<double, 3, 4> X = x.segment<12>(NodeDof(nodal.node, 0)).reshaped(3, 4);
    y.segment<12>(NodeDof(nodal.node, 0)) += (X * nodal.J).reshaped();
  }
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
    for (const NodalMass& nodal : model_.nodal_masses()) {
      for (int k = 0; k < 4; ++k) Q.segment<3>(NodeDof(nodal.node, 3 * k)) += nodal.J(k, 0) * g;
    }
  }
  // Dead nodal forces on positions.
  for (const NodalForce& load : model_.forces()) {
    Q.segment<3>(NodeDof(load.node, kPosition)) += at.scale * load.f.Value(at.t) * load.force;
  }
  // Distributed forces along beams.
  for (const DistributedTerm& term : distributed_) {
    const DistributedForce& load = model_.distributed_forces()[static_cast<std::size_t>(term.load)];
    const double factor = at.scale * load.f.Value(at.t);
    const ModelElement& e = model_.elements()[static_cast<std::size_t>(term.element)];
    if (load.follower) {
      const Vec24 x = Gather(q, term.element);
      for (int k = 0; k < kShapeFunctions; ++k) {
        Vec3 f = Vec3::Zero();
        for (int j = 0; j < kShapeFunctions; ++j) f += term.A(k, j) * x.segment<3>(3 * j);
        Q.segment<3>(NodeDof(e.nodes[k / 4], 3 * (k % 4))) += factor * f;
      }
    } else {
      for (int k = 0; k < kShapeFunctions; ++k) {
        Q.segment<3>(NodeDof(e.nodes[k / 4], 3 * (k % 4))) += factor * term.w(k) * load.force;
      }
    }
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

bool Assembly::AddForceElements(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                Eigen::Ref<Eigen::VectorXd> Q) const {
  bool ok = true;
  for (const auto& f : model_.force_elements()) {
    const auto nd = static_cast<Index>(f->dofs().size());
    ForceVector x(nd), xdot(nd), Qf(nd);
    Gather(f->dofs(), q, x);
    Gather(f->dofs(), v, xdot);
    if (!f->CalcForce(x, xdot, at, Qf)) {
      ok = false;
      continue;
    }
    for (Index i = 0; i < nd; ++i) Q(f->dofs()[static_cast<std::size_t>(i)]) += Qf(i);
  }
  return ok;
}

bool Assembly::CalcForces(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                          Eigen::Ref<Eigen::VectorXd> Q) const {
  bool ok = CalcExternalForces(at, q, Q);
  ok = AddForceElements(at, q, v, Q) && ok;
  // Internal (elastic + damping) forces, subtracted, class by class (threads.hpp); an inverted
  // element (det F <= 0 at a Gauss point) makes the evaluation fail so that a solver cuts its
  // step.
  int inverted = 0;
  for (const std::vector<ElementChunk>& color : colors_) {
    inverted += ForEachInClass(color, [&](int el) {
      const ModelElement& e = model_.elements()[static_cast<std::size_t>(el)];
      Vec24 f;
      const bool bad = !(e.element.CalcForce(Gather(q, el), Gather(v, el), f) > 0.0);
      Q.segment<12>(NodeDof(e.nodes[0], 0)) -= f.head<12>();
      Q.segment<12>(NodeDof(e.nodes[1], 0)) -= f.tail<12>();
      return bad ? 1 : 0;
    });
  }
  return ok && inverted == 0 && Q.allFinite();
}

bool Assembly::AddTangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double wK, double wC,
                          double wM, const BlockValues& kvals) const {
  return Tangent(at, q, v, wK, wC, wM, kvals, false);
}

bool Assembly::SetTangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double wK, double wC,
                          double wM, const BlockValues& kvals) const {
  if (wK != 0.0) return Tangent(at, q, v, wK, wC, wM, kvals, true);
  AssignMass(wM, kvals);
  return Tangent(at, q, v, wK, wC, 0.0, kvals, false);
}

bool Assembly::Tangent(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double wK, double wC,
                       double wM, const BlockValues& kvals, bool assign) const {
  // assign (wK != 0, so that every element writes: BeamElement::HasTangent): the slots no element
  // writes are zeroed and each element run's first writer assigns it, which gives the values
  // zeroing and adding would.
  if (assign) {
    for (const Unwritten& run : unwritten_)
      std::fill(kvals.column(run.col) + run.begin, kvals.column(run.col) + run.end, 0.0);
  }
  // Elements: wK df/dq + wC df/dv (f_int + f_damp = -Q_int).
  // Elements whose contribution is zero for these weights (wK = 0 on an undamped element) are
  // skipped, scatter included. A non-finite element block (any NaN or Inf makes its sum
  // non-finite) is counted here, so that callers need not scan the assembled values.
  int non_finite = 0;
  if (wK != 0.0 || wC != 0.0) {
    for (const std::vector<ElementChunk>& color : colors_) {
      non_finite += ForEachInClass(color, [&](int el) {
        const BeamElement& element = model_.elements()[static_cast<std::size_t>(el)].element;
        if (!element.HasTangent(wK, wC)) return 0;
        Mat24 H = Mat24::Zero();
        element.AddTangent(Gather(q, el), Gather(v, el), wK, wC, H);
        ScatterElement(el, H, kvals, assign ? element_assigns_[static_cast<std::size_t>(el)] : 0);
        return std::isfinite(H.sum()) ? 0 : 1;
      });
    }
  }
  // Mass.
  if (wM != 0.0) MassPass(wM, kvals, false);
  // Force elements: wK (-dQ/dq) + wC (-dQ/dv).
  bool ok = non_finite == 0 && std::isfinite(wM);
  if (wK != 0.0 || wC != 0.0) {
    const auto& forces = model_.force_elements();
    for (std::size_t e = 0; e < forces.size(); ++e) {
      const ForceElement& f = *forces[e];
      const auto nd = static_cast<Index>(f.dofs().size());
      ForceVector x(nd), xdot(nd);
      Gather(f.dofs(), q, x);
      Gather(f.dofs(), v, xdot);
      ForceSquare h = ForceSquare::Zero(nd, nd);
      if (!f.AddTangent(x, xdot, at, wK, wC, h) || !h.allFinite()) {
        ok = false;
        continue;
      }
      for (Index j = 0; j < nd; ++j) {
        double* column = kvals.column(f.dofs()[static_cast<std::size_t>(j)]);
        for (Index i = 0; i < nd; ++i) column[force_slots_[e][static_cast<std::size_t>(j * nd + i)]] += h(i, j);
      }
    }
  }
  // Load stiffness of follower distributed forces: -dQ/dq = -factor (A (x) I3).
  if (wK != 0.0) {
    for (const DistributedTerm& term : distributed_) {
      const DistributedForce& load = model_.distributed_forces()[static_cast<std::size_t>(term.load)];
      if (!load.follower) continue;
      const double factor = at.scale * load.f.Value(at.t);
      Mat24 H = Mat24::Zero();
      for (int k = 0; k < kShapeFunctions; ++k) {
        for (int j = 0; j < kShapeFunctions; ++j) {
          H.block<3, 3>(3 * k, 3 * j).diagonal().setConstant(-wK * factor * term.A(k, j));
        }
      }
      ScatterElement(term.element, H, kvals);
    }
  }
  // Load stiffness of follower moments: -dQ/dq.
  if (wK != 0.0) {
    for (std::size_t i = 0; i < model_.moments().size(); ++i) {
      const NodalMoment& load = model_.moments()[i];
      Mat9 dQ;
      if (!CalcFollowerMomentJacobian(NodeSlopes(q, load.node), at.scale * load.f.Value(at.t) * load.moment, dQ)) {
        ok = false;
        continue;
      }
      for (int j = 0; j < 9; ++j) {
        double* column = kvals.column(NodeDof(load.node, kSlopeX + j));
        for (int r = 0; r < 9; ++r) column[moment_slots_[i][9 * j + r]] -= wK * dQ(r, j);
      }
    }
  }
  return ok;
}

void Assembly::AssignMass(double wM, const BlockValues& kvals) const { MassPass(wM, kvals, true); }

void Assembly::MassPass(double wM, const BlockValues& kvals, bool assign) const {
  for (Index c = 0; c < qq_.cols; ++c) {
    double* column = kvals.column(c);
    const double* mass = mass_values_.data();
    const Index begin = qq_.colptr[c], end = qq_.colptr[c + 1];
    if (assign) {
      for (Index k = begin; k < end; ++k) column[k] = wM * mass[k];
    } else {
      for (Index k = begin; k < end; ++k) column[k] += wM * mass[k];
    }
  }
}

void Assembly::AddConstraintHessian(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& lambda,
                                    double w, const BlockValues& kvals) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const Constraint& con = *constraints[c];
    if (con.is_linear()) continue;
    const std::vector<int>& dofs = con.dofs();
    const auto nd = static_cast<Index>(dofs.size());
    const ConstraintVector x = GatherConstraint(con, q);
    const ConstraintVector lambda_c = lambda.segment(constraint_offset_[c], con.size());
    ConstraintSquare h = ConstraintSquare::Zero(nd, nd);
    con.AddHessian(x, at, lambda_c, w, h);
    for (Index j = 0; j < nd; ++j) {
      double* column = kvals.column(dofs[static_cast<std::size_t>(j)]);
      for (Index i = 0; i < nd; ++i) column[constraint_h_slots_[c][static_cast<std::size_t>(j * nd + i)]] += h(i, j);
    }
  }
}

void Assembly::CalcPhi(const Instant& at, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> phi) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    constraints[c]->CalcPhi(GatherConstraint(*constraints[c], q), at,
                            phi.segment(constraint_offset_[c], constraints[c]->size()));
  }
}

void Assembly::CalcPhiT(const Instant& at, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> phi_t) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    constraints[c]->CalcPhiT(GatherConstraint(*constraints[c], q), at,
                             phi_t.segment(constraint_offset_[c], constraints[c]->size()));
  }
}

void Assembly::CalcGamma(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                         Eigen::Ref<Eigen::VectorXd> gamma) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    constraints[c]->CalcGamma(GatherConstraint(*constraints[c], q), GatherConstraint(*constraints[c], v), at,
                              gamma.segment(constraint_offset_[c], constraints[c]->size()));
  }
}

void Assembly::CalcConstraintJacobian(const Instant& at, const Eigen::VectorXd& q, std::span<double> gvals) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const Constraint& con = *constraints[c];
    ConstraintRows g(con.size(), static_cast<Index>(con.dofs().size()));
    con.CalcJacobian(GatherConstraint(con, q), at, g);
    const double* values = g.data();
    for (std::size_t k = 0; k < constraint_g_slots_[c].size(); ++k) gvals[constraint_g_slots_[c][k]] = values[k];
  }
}

void Assembly::CalcVelocityConstraintJacobian(const Instant& at, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                              std::span<double> gq_vals) const {
  const auto& constraints = model_.constraints();
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const Constraint& con = *constraints[c];
    const std::vector<Index>& slots = constraint_g_slots_[c];
    if (con.is_linear() && !con.phi_t_depends_on_q()) {
      for (Index slot : slots) gq_vals[slot] = 0.0;
      continue;
    }
    // Row i of (G v)_q is (H_i v)^T with H_i the Hessian of Phi_i (AddHessian with lambda = e_i),
    // and (Phi_t)_q adds to it.
    const auto nd = static_cast<Index>(con.dofs().size());
    const ConstraintVector x = GatherConstraint(con, q), xdot = GatherConstraint(con, v);
    ConstraintRows gq(con.size(), nd);
    con.CalcPhiTJacobian(x, at, gq);
    if (!con.is_linear()) {
      for (int row = 0; row < con.size(); ++row) {
        ConstraintVector unit = ConstraintVector::Zero(con.size());
        unit(row) = 1.0;
        ConstraintSquare h = ConstraintSquare::Zero(nd, nd);
        con.AddHessian(x, at, unit, 1.0, h);
        gq.row(row) += (h * xdot).transpose();
      }
    }
    const double* values = gq.data();
    for (std::size_t k = 0; k < slots.size(); ++k) gq_vals[slots[k]] = values[k];
  }
}

double Assembly::KineticEnergy(const Eigen::VectorXd& v) const {
  Eigen::VectorXd Mv(v.size());
  MultiplyMass(v, Mv);
  return 0.5 * v.dot(Mv);
}

double Assembly::StrainEnergy(const Eigen::VectorXd& q) const {
  double U = 0.0;
  for (std::size_t el = 0; el < model_.elements().size(); ++el) {
    U += model_.elements()[el].element.StrainEnergy(Gather(q, static_cast<int>(el)));
  }
  for (const auto& f : model_.force_elements()) {
    ForceVector x(static_cast<Index>(f->dofs().size()));
    Gather(f->dofs(), q, x);
    U += f->Energy(x);
  }
  return U;
}

double Assembly::GravityPotential(const Instant& at, const Eigen::VectorXd& q) const {
  double V = 0.0;
  for (const GravityLoad& load : model_.gravity()) {
    const Vec3 g = at.scale * load.f.Value(at.t) * load.g;
    for (const ModelElement& e : model_.elements()) {
      const Vec8& shape = e.element.gravity_shape();
      for (int k = 0; k < kShapeFunctions; ++k)
        V -= shape(k) * g.dot(q.segment<3>(NodeDof(e.nodes[k / 4], 3 * (k % 4))));
    }
    for (const NodalMass& nodal : model_.nodal_masses()) {
      for (int k = 0; k < 4; ++k) V -= nodal.J(k, 0) * g.dot(q.segment<3>(NodeDof(nodal.node, 3 * k)));
    }
  }
  return V;
}

}  // namespace ancf
