// The paper's pendulum for the dynamics tests, and the rigid physical pendulum it is compared
// with (docs/validation.md, section 1).
#pragma once

#include <memory>

#include "constraints/spherical_to_ground.hpp"
#include "engine/model/model.hpp"

namespace ancf::test {

// Rigid physical pendulum: the angle at t = 0.5 s [rad], the time of the vertical [s] and the
// energy scale m g d of the swing [J].
inline constexpr double kRigidAngleAtHalfSecond = 1.500989;
inline constexpr double kRigidVerticalTime = 0.5136813155;
inline constexpr double kMgd = 3.401666667 * 9.81 * 0.6538461538;

// The paper's beam (TaperedBeamSpec defaults: L = 1 m, 10 mm -> 30 mm square, nu = 0.3,
// rho = 7850 kg/m^3, taper II) with Young's modulus E [Pa], along +x from the origin, pinned at
// node 0, gravity -9.81 m/s^2 along y.
inline Model Pendulum(double E, int elements) {
  Model model;
  TaperedBeamSpec spec;
  spec.elements = elements;
  spec.material.E = E;
  model.AddTaperedBeam(spec);
  model.AddConstraint(MakeSphericalToGround(0, Vec3::Zero()));
  model.AddGravity({Vec3(0.0, -9.81, 0.0), {}});
  return model;
}

}  // namespace ancf::test
