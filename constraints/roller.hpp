// Roller: chosen position components of a node fixed at those of a point p (DESIGN §3.5),
//   Phi_i = r_c - p_c   for each fixed component c (ascending), 1 to 3 equations, m.
// The node slides freely along the directions that are not fixed.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "constraints/common.hpp"
#include "engine/model/constraint.hpp"

namespace ancf {

class Roller final : public Constraint {
 public:
  // node >= 0; fixed[c] fixes component c (x, y, z) of r, at least one; point p [m], finite.
  Roller(int node, std::array<bool, 3> fixed, const Vec3& point);

  std::string kind() const override { return "roller"; }
  std::string Describe() const override;
  bool is_linear() const override { return true; }

  // Fixed position components (0, 1, 2 for x, y, z), ascending: row i fixes components()[i].
  const std::vector<int>& components() const { return components_; }

  void CalcPhi(const ConstVecRef& x, const Instant& at, VecRef phi) const override;
  void CalcJacobian(const ConstVecRef& x, const Instant& at, MatRef G) const override;
  void CalcGamma(const ConstVecRef& x, const ConstVecRef& xdot, const Instant& at, VecRef gamma) const override;

 private:
  int node_;
  std::vector<int> components_;
  Vec3 point_;
};

}  // namespace ancf
