// Prescribed coordinate: Phi = x - (q0 + s A f(t)), Phi_q = 1, Phi_t = -s A f'(t), gamma = s A f''(t).
#include "constraints/prescribed_motion.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "constraints/common.hpp"
#include "constraints/linear_constraint.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

constexpr const char* kOwner = "prescribed motion";

// Unit of coordinate component: m for the position, dimensionless for the gradients.
std::string UnitOf(int component) { return component < kSlopeX ? "m" : "(dimensionless)"; }

// Throw "prescribed motion <name> = <value> <unit>: must be finite" unless value is finite.
void RequireFiniteValue(const char* name, double value, int component) {
  if (std::isfinite(value)) return;
  throw std::invalid_argument(std::string(kOwner) + " " + name + " = " + FormatNumber(value) + " " + UnitOf(component) +
                              ": must be finite");
}

}  // namespace

std::unique_ptr<Constraint> MakePrescribedMotion(int node, int component, double q0, double amplitude, TimeFunction f) {
  RequireNode(kOwner, "node", node);
  if (component < 0 || component >= kNodeDofs) {
    throw std::invalid_argument(std::string(kOwner) + " component = " + std::to_string(component) +
                                ": must be in 0..11 (r, r_x, r_y, r_z)");
  }
  RequireFiniteValue("q0", q0, component);
  RequireFiniteValue("amplitude", amplitude, component);
  // Name the parameter in front of the time function's own message.
  try {
    Validate(f);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(kOwner) + " time function f: " + e.what());
  }
  const char* vector_names[] = {"r", "r_x", "r_y", "r_z"};
  std::string description =
      "prescribed motion of node " + std::to_string(node) + " coordinate " + std::to_string(component) + " (";
  description += "xyz"[component % 3];
  description += std::string(" of ") + vector_names[component / 3] + "): " + FormatNumber(q0) + " + " +
                 FormatNumber(amplitude) + " " + UnitOf(component) + " x " + f.Describe();
  return std::make_unique<LinearConstraint>(
      "prescribed", description, std::vector<int>{NodeDof(node, component)}, std::vector<int>{node},
      Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, q0), Eigen::VectorXd::Constant(1, amplitude), f);
}

}  // namespace ancf
