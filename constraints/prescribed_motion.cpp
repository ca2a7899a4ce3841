// Prescribed coordinate: Phi = x - (q0 + s A f(t)), Phi_q = 1, Phi_t = -s A f'(t), gamma = s A f''(t).
#include "constraints/prescribed_motion.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "constraints/common.hpp"
#include "constraints/linear_constraint.hpp"
#include "engine/base/errors.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

constexpr const char* kOwner = "prescribed motion";

// Throw InvalidParameter(key, "prescribed motion <name> = <value> <unit>: must be finite")
// unless value is finite.
void RequireFiniteValue(const char* key, const char* name, double value, int component) {
  if (std::isfinite(value)) return;
  throw InvalidParameter(key, std::string(kOwner) + " " + name + " = " + FormatNumber(value) + " " +
                                  std::string(CoordinateUnit(component)) + ": must be finite");
}

}  // namespace

std::unique_ptr<Constraint> MakePrescribedMotion(int node, int component, double q0, double amplitude, TimeFunction f) {
  RequireNode(kOwner, "node", node);
  if (component < 0 || component >= kNodeDofs) {
    throw InvalidParameter("component", std::string(kOwner) + " component = " + std::to_string(component) +
                                            ": must be in 0..11 (r, r_x, r_y, r_z)");
  }
  RequireFiniteValue("value", "q0", q0, component);
  RequireFiniteValue("amplitude", "amplitude", amplitude, component);
  // Name the parameter in front of the time function's own message.
  try {
    WithinObject("function", [&]() { Validate(f); });
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(e.key(), std::string(kOwner) + " time function f: " + e.what());
  }
  const char* vector_names[] = {"r", "r_x", "r_y", "r_z"};
  std::string description =
      "prescribed motion of node " + std::to_string(node) + " coordinate " + std::to_string(component) + " (";
  description += "xyz"[component % 3];
  description += std::string(" of ") + vector_names[component / 3] + "): " + FormatNumber(q0) + " + " +
                 FormatNumber(amplitude) + " " + std::string(CoordinateUnit(component)) + " x " + f.Describe();
  return std::make_unique<LinearConstraint>(
      "prescribed", description, std::vector<int>{NodeDof(node, component)}, std::vector<int>{node},
      Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, q0), Eigen::VectorXd::Constant(1, amplitude), f);
}

}  // namespace ancf
