// Reference scales (see scales.hpp).
#include "engine/assembly/scales.hpp"

#include <algorithm>
#include <cmath>

namespace ancf {

ReferenceScales Scales(const Assembly& assembly, const Instant& loads) {
  const Model& model = assembly.model();
  ReferenceScales s;
  // Length: the longest beam, or twice the largest rigid body's length (RigidBodyLength).
  double length = 0.0;
  for (const Body& b : model.bodies()) length = std::max(length, b.spec.length);
  for (const RigidBody& b : model.rigid_bodies()) length = std::max(length, 2.0 * RigidBodyLength(b.spec));
  s.length = length > 0.0 ? length : 1.0;
  // Velocity: free fall over L under the net gravity.
  Vec3 g = Vec3::Zero();
  for (const GravityLoad& load : model.gravity()) g += load.g;
  const double g_norm = g.norm();
  s.velocity = g_norm > 0.0 ? std::sqrt(g_norm * s.length) : s.length;
  // Force: the weight or the largest external load component.
  Eigen::VectorXd Q_ext(assembly.num_q());
  assembly.CalcExternalForces(loads, model.reference(), Q_ext);
  const double force = std::max(model.mass() * g_norm, Q_ext.size() ? Q_ext.cwiseAbs().maxCoeff() : 0.0);
  s.load = std::isfinite(force) ? force : 0.0;
  s.force = s.load > 0.0 ? s.load : 1.0;
  // Axial stiffness: the largest E A at either end of an element.
  for (const ModelElement& e : model.elements()) {
    const Section& sec = e.element.section();
    s.axial_stiffness =
        std::max(s.axial_stiffness, e.element.material().E * std::max(sec.a0 * sec.b0, sec.a1 * sec.b1));
  }
  return s;
}

}  // namespace ancf
