// Force elements: spring-damper, rotational spring-damper and torque (see force_elements.hpp).
#include "constraints/force_elements.hpp"

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/loads.hpp"

namespace ancf {
namespace {

using Vector = RelativeAngle::Vector;
using Square = RelativeAngle::Square;

// Shortest spring [m] whose direction is defined: a spring that reaches it cannot be evaluated.
constexpr double kMinSpringLength = 1e-12;

std::vector<int> NodesOf(const JointSide& i, const JointSide& j) {
  std::vector<int> nodes{i.node};
  if (!j.is_ground()) nodes.push_back(j.node);
  return nodes;
}

int VectorsOf(const JointSide& j) { return j.is_ground() ? 4 : 8; }

// s_a y_a + s_b y_b.
NodalCombination Combine(const NodalCombination& y_a, double s_a, const NodalCombination& y_b, double s_b) {
  NodalCombination y;
  for (std::size_t k = 0; k < y.alpha.size(); ++k) y.alpha[k] = s_a * y_a.alpha[k] + s_b * y_b.alpha[k];
  y.constant = s_a * y_a.constant + s_b * y_b.constant;
  return y;
}

// The gradient and the (constant) Hessian of a . b over x.
void DotDerivatives(const DotTerm& t, const ConstVecRef& x, int vectors, Vector& g, Square& h) {
  const Vec3 a = t.a.Value(x), b = t.b.Value(x);
  g.setZero(3 * vectors);
  h.setZero(3 * vectors, 3 * vectors);
  for (int k = 0; k < vectors; ++k) {
    const double ak = t.a.alpha[static_cast<std::size_t>(k)], bk = t.b.alpha[static_cast<std::size_t>(k)];
    g.segment<3>(3 * k) = t.weight * (ak * b + bk * a);
    for (int l = 0; l < vectors; ++l) {
      const double al = t.a.alpha[static_cast<std::size_t>(l)], bl = t.b.alpha[static_cast<std::size_t>(l)];
      h.block<3, 3>(3 * k, 3 * l).diagonal().setConstant(t.weight * (ak * bl + bk * al));
    }
  }
}

void RequireRate(double value, const char* key, const std::string& owner, const char* unit) {
  RequireParameter(std::isfinite(value) && value >= 0.0, key, value, unit, "finite and >= 0 (" + owner + ")");
}

class SpringDamper final : public ForceElement {
 public:
  SpringDamper(std::string description, std::vector<int> nodes, int vectors, NodalCombination d, double k, double c,
               double l0)
      : ForceElement("spring-damper", std::move(description), std::move(nodes)),
        vectors_(vectors),
        d_(d),
        k_(k),
        c_(c),
        l0_(l0) {}

  bool CalcForce(const ConstVecRef& x, const ConstVecRef& xdot, const Instant&, VecRef Q) const override {
    State s;
    if (!Compute(x, xdot, s)) return false;
    const Vec3 f = -s.force * s.e;
    for (int k = 0; k < vectors_; ++k) Q.segment<3>(3 * k) = d_.alpha[static_cast<std::size_t>(k)] * f;
    return true;
  }

  bool AddTangent(const ConstVecRef& x, const ConstVecRef& xdot, const Instant&, double wK, double wC,
                  MatRef H) const override {
    State s;
    if (!Compute(x, xdot, s)) return false;
    // f = -s e, s = k (l - l0) + c e . d'; de/dd = P / l with P = I - e e^T.
    const Mat3 P = Mat3::Identity() - s.e * s.e.transpose();
    const Mat3 df_dd = -s.e * (k_ * s.e + c_ * P * s.rate / s.length).transpose() - s.force * P / s.length;
    const Mat3 df_drate = -c_ * s.e * s.e.transpose();
    const Mat3 block = -(wK * df_dd + wC * df_drate);
    for (int k = 0; k < vectors_; ++k) {
      for (int l = 0; l < vectors_; ++l) {
        const double w = d_.alpha[static_cast<std::size_t>(k)] * d_.alpha[static_cast<std::size_t>(l)];
        if (w != 0.0) H.block<3, 3>(3 * k, 3 * l) += w * block;
      }
    }
    return true;
  }

  double Energy(const ConstVecRef& x) const override {
    const double stretch = d_.Value(x).norm() - l0_;
    return 0.5 * k_ * stretch * stretch;
  }

 private:
  struct State {
    Vec3 e, rate;
    double length, force;
  };
  bool Compute(const ConstVecRef& x, const ConstVecRef& xdot, State& s) const {
    const Vec3 d = d_.Value(x);
    s.length = d.norm();
    if (!(s.length > kMinSpringLength)) return false;
    s.e = d / s.length;
    s.rate = d_.Rate(xdot);
    s.force = k_ * (s.length - l0_) + c_ * s.e.dot(s.rate);
    return std::isfinite(s.force);
  }

  int vectors_;
  NodalCombination d_;  // p_i - p_j
  double k_, c_, l0_;
};

class RotationalSpringDamper final : public ForceElement {
 public:
  RotationalSpringDamper(std::string description, std::vector<int> nodes, RelativeAngle angle, double k, double c)
      : ForceElement("rotational-spring-damper", std::move(description), std::move(nodes)),
        angle_(std::move(angle)),
        k_(k),
        c_(c) {}

  bool CalcForce(const ConstVecRef& x, const ConstVecRef& xdot, const Instant&, VecRef Q) const override {
    double theta = 0.0;
    Vector g;
    Square h;
    if (!angle_.Derivatives(x, theta, g, h)) return false;
    Q = -(k_ * theta + c_ * g.dot(xdot)) * g;
    return true;
  }

  bool AddTangent(const ConstVecRef& x, const ConstVecRef& xdot, const Instant&, double wK, double wC,
                  MatRef H) const override {
    double theta = 0.0;
    Vector g;
    Square h;
    if (!angle_.Derivatives(x, theta, g, h)) return false;
    // Q = tau g, tau = -(k theta + c g . xdot): dQ/dx = tau h - g (k g + c h xdot)^T, dQ/dxdot = -c g g^T.
    const double tau = -(k_ * theta + c_ * g.dot(xdot));
    const Vector dtau = k_ * g + c_ * h * xdot;
    H -= wK * (tau * h - g * dtau.transpose());
    H += (wC * c_) * g * g.transpose();
    return true;
  }

  double Energy(const ConstVecRef& x) const override {
    const double theta = angle_.Value(x);
    return 0.5 * k_ * theta * theta;
  }

 private:
  RelativeAngle angle_;
  double k_, c_;
};

class Torque final : public ForceElement {
 public:
  Torque(std::string description, std::vector<int> nodes, Vec3 axis, double torque, TimeFunction f)
      : ForceElement("torque", std::move(description), std::move(nodes)), d_(axis), torque_(torque), f_(std::move(f)) {}

  bool CalcForce(const ConstVecRef& x, const ConstVecRef&, const Instant& at, VecRef Q) const override {
    Q.setZero();
    const Vec3 M = Moment(x, at);
    for (std::size_t n = 0; n < nodes().size(); ++n) {
      Vec9 Qn;
      if (!CalcFollowerMomentForce(Slopes(x, n), n == 0 ? M : Vec3(-M), Qn)) return false;
      Q.segment<9>(kNodeDofs * static_cast<int>(n) + kSlopeX) = Qn;
    }
    return true;
  }

  bool AddTangent(const ConstVecRef& x, const ConstVecRef&, const Instant& at, double wK, double,
                  MatRef H) const override {
    if (wK == 0.0) return true;
    const Vec3 M = Moment(x, at);
    const double T = at.scale * torque_ * f_.Value(at.t);
    for (std::size_t n = 0; n < nodes().size(); ++n) {
      const double sign = n == 0 ? 1.0 : -1.0;
      const int row = kNodeDofs * static_cast<int>(n) + kSlopeX;
      Mat9 dQ;
      Mat3 dual;
      if (!CalcFollowerMomentJacobian(Slopes(x, n), sign * M, dQ) || !CalcDualBasis(Slopes(x, n), dual)) return false;
      H.block<9, 9>(row, row) -= wK * dQ;
      // M = T sum_l d_l r_l of node i: dQ_k/dr_l(i) = -sign/2 T d_l [g^k]x.
      for (int k = 0; k < 3; ++k) {
        const Vec3 gk = dual.col(k);
        Mat3 cross;
        cross << 0, -gk.z(), gk.y(), gk.z(), 0, -gk.x(), -gk.y(), gk.x(), 0;
        for (int l = 0; l < 3; ++l) {
          H.block<3, 3>(row + 3 * k, kSlopeX + 3 * l) -= wK * (-0.5 * sign * T * d_(l)) * cross;
        }
      }
    }
    return true;
  }

 private:
  static Vec9 Slopes(const ConstVecRef& x, std::size_t node) {
    return x.segment<9>(kNodeDofs * static_cast<int>(node) + kSlopeX);
  }
  Vec3 Moment(const ConstVecRef& x, const Instant& at) const {
    const Vec9 s = Slopes(x, 0);
    return at.scale * torque_ * f_.Value(at.t) *
           (d_(0) * s.segment<3>(0) + d_(1) * s.segment<3>(3) + d_(2) * s.segment<3>(6));
  }

  Vec3 d_;  // the axis in node i's local basis
  double torque_;
  TimeFunction f_;
};

std::string Between(const JointSide& i, const JointSide& j) { return i.name + " and " + j.name; }

void RequireSides(const JointSide& i, const JointSide& j, const std::string& owner) {
  if (i.is_ground()) throw InvalidParameter("node", owner + " node = ground: the first side must be a body");
  if (i.node == j.node) throw InvalidParameter("to", owner + " to = " + j.name + ": must differ from node = " + i.name);
}

}  // namespace

RelativeAngle::RelativeAngle(const JointSide& i, const JointSide& j, const Vec3& axis) : dofs_(3 * VectorsOf(j)) {
  RequireSides(i, j, "revolute angle");
  const Vec3 a = UnitAxis(axis, "axis", "revolute");
  const Vec3 b1 = Perpendicular(a), b2 = a.cross(b1);
  const NodalCombination c_i = MarkerDirection(i, b1, 0);
  cos_ = {1.0, c_i, MarkerDirection(j, b1, 1)};
  sin_ = {1.0, c_i, MarkerDirection(j, b2, 1)};
}

double RelativeAngle::Value(const ConstVecRef& x) const {
  const double c = cos_.a.Value(x).dot(cos_.b.Value(x));
  const double s = sin_.a.Value(x).dot(sin_.b.Value(x));
  return std::atan2(s, c);
}

bool RelativeAngle::Derivatives(const ConstVecRef& x, double& theta, Vector& g, Square& h) const {
  const int vectors = dofs_ / 3;
  const double c = cos_.a.Value(x).dot(cos_.b.Value(x));
  const double s = sin_.a.Value(x).dot(sin_.b.Value(x));
  const double r2 = c * c + s * s;
  if (!(r2 > 0.0) || !std::isfinite(r2)) return false;
  Vector gc, gs;
  Square hc, hs;
  DotDerivatives(cos_, x, vectors, gc, hc);
  DotDerivatives(sin_, x, vectors, gs, hs);
  theta = std::atan2(s, c);
  g = (c * gs - s * gc) / r2;
  // d/dx of (c gs - s gc) / r2, with d(r2)/dx = 2 (c gc + s gs).
  h = (gs * gc.transpose() - gc * gs.transpose() + c * hs - s * hc) / r2 - 2.0 * g * (c * gc + s * gs).transpose() / r2;
  return true;
}

std::unique_ptr<ForceElement> MakeSpringDamper(const SpringDamperSpec& spec) {
  const std::string owner = "spring-damper";
  RequireSides(spec.node, spec.to, owner);
  RequireFinite(owner, "point", spec.point, "m", "point");
  RequireFinite(owner, "point2", spec.point2, "m", "point2");
  RequireRate(spec.stiffness, "stiffness", owner, "N/m");
  RequireRate(spec.damping, "damping", owner, "N s/m");
  if (spec.stiffness == 0.0 && spec.damping == 0.0) {
    throw InvalidParameter("stiffness", owner + " stiffness = 0 N/m and damping = 0 N s/m: one must be > 0");
  }
  const double reference = (spec.point - spec.point2).norm();
  if (!(reference > kMinSpringLength)) {
    throw InvalidParameter("point2", owner + " point2 = " + FormatVector(spec.point2) +
                                         " m: must differ from point (a spring needs a direction)");
  }
  double l0 = reference;
  if (spec.length >= 0.0 || !std::isfinite(spec.length)) {
    RequireParameter(std::isfinite(spec.length) && spec.length > 0.0, "length", spec.length, "m",
                     "> 0 (the free length of the spring-damper)");
    l0 = spec.length;
  }
  const NodalCombination d =
      Combine(MarkerPoint(spec.node, spec.point, 0), 1.0, MarkerPoint(spec.to, spec.point2, 1), -1.0);
  return std::make_unique<SpringDamper>(owner + " between " + Between(spec.node, spec.to), NodesOf(spec.node, spec.to),
                                        VectorsOf(spec.to), d, spec.stiffness, spec.damping, l0);
}

std::unique_ptr<ForceElement> MakeRotationalSpringDamper(const RotationalSpringDamperSpec& spec) {
  const std::string owner = "rotational-spring-damper";
  RelativeAngle angle(spec.node, spec.to, spec.axis);
  RequireRate(spec.stiffness, "stiffness", owner, "N m/rad");
  RequireRate(spec.damping, "damping", owner, "N m s/rad");
  if (spec.stiffness == 0.0 && spec.damping == 0.0) {
    throw InvalidParameter("stiffness", owner + " stiffness = 0 N m/rad and damping = 0 N m s/rad: one must be > 0");
  }
  return std::make_unique<RotationalSpringDamper>(owner + " between " + Between(spec.node, spec.to),
                                                  NodesOf(spec.node, spec.to), std::move(angle), spec.stiffness,
                                                  spec.damping);
}

std::unique_ptr<ForceElement> MakeTorque(const TorqueSpec& spec) {
  const std::string owner = "torque";
  RequireSides(spec.node, spec.to, owner);
  const Vec3 a = UnitAxis(spec.axis, "axis", owner);
  RequireParameter(std::isfinite(spec.torque), "torque", spec.torque, "N m", "finite");
  const NodalCombination d = MarkerDirection(spec.node, a, 0);
  const Vec3 local(d.alpha[1], d.alpha[2], d.alpha[3]);
  return std::make_unique<Torque>(
      owner + " on " + spec.node.name + (spec.to.is_ground() ? "" : " against " + spec.to.name),
      NodesOf(spec.node, spec.to), local, spec.torque, spec.function);
}

}  // namespace ancf
