// A torque-free rigid body in natural coordinates: energy and angular momentum are conserved to
// the integrator tolerance, and of the three principal axes only the intermediate one is an
// unstable spin axis (Euler's equations; the tennis-racket theorem).
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/assembly/assembly.hpp"
#include "engine/dynamics/generalized_alpha.hpp"
#include "engine/dynamics/ida_integrator.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/model.hpp"

namespace ancf {
namespace {

// Principal moments [kg m^2] (2 < 3 < 4: a strict triangle), spin rate [rad/s], the small
// rate [rad/s] about a second axis that starts the motion off the axis, and the run [s]: the
// intermediate axis' perturbation grows like exp(s t) with s = w sqrt((I2 - I1)(I3 - I2)/(I1 I3))
// = 1.77 / s, by about 1e3 in 4 s, while the stable axes' stays of its initial size.
const Vec3 kMoments(2.0, 3.0, 4.0);
constexpr double kSpin = 5.0;
constexpr double kPerturbation = 1e-3;
constexpr double kDuration = 6.0;
// IDA's relative tolerance and the drift it allows in energy and angular momentum over the run
// (relative): the BDF error per step is rtol-sized and accumulates over the ~1e3 steps.
constexpr double kRtol = 1e-9;
constexpr double kConservation = 1e-5;
// Largest constraint violation at the output times [m]: IDA's corrector stops within a fraction
// of an error weight rtol |q| + atol (atol = rtol L_ref, L_ref = 3.7 m for this body, twice its
// mass radius), and the output is interpolated: a few weights.
constexpr double kPhiTolerance = 30.0 * kRtol;
// An axis is stable when its tilt from the initial spin axis stays below this [rad], and
// unstable when it exceeds kUnstableTilt at some time.
constexpr double kStableTilt = 1e-2;
constexpr double kUnstableTilt = 1.0;

struct Spin {
  Model model;
  Eigen::VectorXd v0;
};

// The body's axes u, v, w at the reference are the global axes; it spins about axis `axis` at
// kSpin with kPerturbation about the next one.
Spin SpinningBody(int axis) {
  Spin s;
  RigidBodySpec spec;
  spec.name = "top";
  spec.mass = 1.3;
  spec.inertia = kMoments.asDiagonal();
  s.model.AddRigidBody(spec);
  Vec3 w = Vec3::Zero();
  w(axis) = kSpin;
  w((axis + 1) % 3) = kPerturbation;
  s.v0 = Eigen::VectorXd::Zero(12);
  for (int k = 0; k < 3; ++k) s.v0.segment<3>(3 + 3 * k) = w.cross(Vec3::Unit(k));
  return s;
}

// Angular momentum about the centre, H = sum_kl J_kl u_k x u_l' (J the body's second moments).
Vec3 AngularMomentum(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const Vec3 J(0.5 * kMoments.sum() - kMoments(0), 0.5 * kMoments.sum() - kMoments(1),
               0.5 * kMoments.sum() - kMoments(2));
  Vec3 H = Vec3::Zero();
  for (int k = 0; k < 3; ++k) H += J(k) * q.segment<3>(3 + 3 * k).cross(v.segment<3>(3 + 3 * k));
  return H;
}

// The run of a spinning body: kDuration, outputs every 0.05 s, from its initial velocities.
DynamicSettings SpinRun(const Spin& s) {
  DynamicSettings dyn;
  dyn.t_end = kDuration;
  dyn.output_dt = 0.05;
  dyn.v0 = s.v0;
  return dyn;
}

// Largest angle [rad] between the body's spin axis and its initial direction.
double MaxTilt(const Trajectory& traj, int axis) {
  double tilt = 0.0;
  for (const Sample& s : traj.samples) {
    const Vec3 e = s.q.segment<3>(3 + 3 * axis).normalized();
    tilt = std::max(tilt, std::acos(std::clamp(e(axis), -1.0, 1.0)));
  }
  return tilt;
}

TEST(RigidBodyDynamics, TorqueFreeSpinConservesEnergyAndMomentumAndOnlyTheIntermediateAxisTumbles) {
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE("spin about principal axis " + std::to_string(axis + 1));
    const Spin s = SpinningBody(axis);
    const Assembly assembly(s.model);
    IdaSettings ida;
    ida.rtol = kRtol;
    const Trajectory traj = IntegrateIda(assembly, SpinRun(s), ida);
    ASSERT_TRUE(traj.report.ok()) << traj.report.message;
    const Sample& first = traj.samples.front();
    const Vec3 H0 = AngularMomentum(first.q, first.v);
    EXPECT_NEAR(first.kinetic, 0.5 * kMoments(axis) * kSpin * kSpin, 1e-3 * first.kinetic);
    for (const Sample& sample : traj.samples) {
      EXPECT_NEAR(sample.kinetic, first.kinetic, kConservation * first.kinetic) << sample.t;
      EXPECT_LE((AngularMomentum(sample.q, sample.v) - H0).norm(), kConservation * H0.norm()) << sample.t;
      EXPECT_LE(sample.phi_max, kPhiTolerance) << sample.t;
    }
    const double tilt = MaxTilt(traj, axis);
    if (axis == 1) {
      EXPECT_GT(tilt, kUnstableTilt);
    } else {
      EXPECT_LT(tilt, kStableTilt);
    }
  }
}

// Generalized-alpha agrees on the qualitative answer and keeps the energy to its own accuracy
// (second order, h w = 0.01: relative energy change of order (h w)^2).
TEST(RigidBodyDynamics, GeneralizedAlphaSeesTheSameStabilityOfTheAxes) {
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE("spin about principal axis " + std::to_string(axis + 1));
    const Spin s = SpinningBody(axis);
    const Assembly assembly(s.model);
    GeneralizedAlphaSettings alpha;
    alpha.dt = 2e-3;
    alpha.rtol = 1e-9;
    const Trajectory traj = IntegrateGeneralizedAlpha(assembly, SpinRun(s), alpha);
    ASSERT_TRUE(traj.report.ok()) << traj.report.message;
    const double tilt = MaxTilt(traj, axis);
    if (axis == 1) {
      EXPECT_GT(tilt, kUnstableTilt);
    } else {
      EXPECT_LT(tilt, kStableTilt);
    }
    EXPECT_NEAR(traj.samples.back().kinetic, traj.samples.front().kinetic, 1e-3 * traj.samples.front().kinetic);
  }
}

}  // namespace
}  // namespace ancf
