// Prescribed coordinate: Phi = x - q0 - s A f(t), Phi_q = 1, Phi_t = -s A f'(t), gamma = s A f''(t).
#include "constraints/prescribed_motion.hpp"

#include <cmath>
#include <stdexcept>

#include "constraints/common.hpp"
#include "engine/base/format.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

constexpr const char* kOwner = "prescribed motion";

// Return component; throw unless it is one of the 12 nodal coordinates.
int RequireComponent(int component) {
  if (component >= 0 && component < kNodeDofs) return component;
  throw std::invalid_argument(std::string(kOwner) + " component = " + std::to_string(component) +
                              ": must be in 0..11 (r, r_x, r_y, r_z)");
}

// Unit of coordinate component: m for the position, dimensionless for the gradients.
std::string UnitOf(int component) { return component < kSlopeX ? "m" : "(dimensionless)"; }

// Throw "prescribed motion <name> = <value> <unit>: must be finite" unless value is finite.
void RequireFiniteValue(const char* name, double value, int component) {
  if (std::isfinite(value)) return;
  throw std::invalid_argument(std::string(kOwner) + " " + name + " = " + FormatNumber(value) + " " +
                              UnitOf(component) + ": must be finite");
}

}  // namespace

PrescribedMotion::PrescribedMotion(int node, int component, double q0, double amplitude, TimeFunction f)
    : Constraint(1, {NodeDof(RequireNode(kOwner, "node", node), RequireComponent(component))}, {node}),
      node_(node),
      component_(component),
      q0_(q0),
      amplitude_(amplitude),
      f_(f) {
  RequireFiniteValue("q0", q0_, component_);
  RequireFiniteValue("amplitude", amplitude_, component_);
  // Name the parameter in front of the time function's own message.
  try {
    Validate(f_);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(kOwner) + " time function f: " + e.what());
  }
}

std::string PrescribedMotion::Describe() const {
  const char* vector_names[] = {"r", "r_x", "r_y", "r_z"};
  const char* axis_names = "xyz";
  return "prescribed motion of node " + std::to_string(node_) + " coordinate " + std::to_string(component_) + " (" +
         axis_names[component_ % 3] + " of " + vector_names[component_ / 3] + "): " + FormatNumber(q0_) + " + " +
         FormatNumber(amplitude_) + " " + UnitOf(component_) + " x " + f_.Describe();
}

double PrescribedMotion::Target(const Instant& at) const { return q0_ + at.scale * amplitude_ * f_.Value(at.t); }

void PrescribedMotion::CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const {
  phi(0) = x(0) - Target(at);
}

void PrescribedMotion::CalcJacobian(const ConstVecRef&, const Instant&, MatRef G) const { G(0, 0) = 1.0; }

void PrescribedMotion::CalcPhiT(const ConstVecRef&, const Instant& at, VecRef phi_t) const {
  phi_t(0) = -at.scale * amplitude_ * f_.Rate(at.t);
}

void PrescribedMotion::CalcGamma(const ConstVecRef&, const ConstVecRef&, const Instant& at, VecRef gamma) const {
  gamma(0) = at.scale * amplitude_ * f_.Acceleration(at.t);
}

}  // namespace ancf
