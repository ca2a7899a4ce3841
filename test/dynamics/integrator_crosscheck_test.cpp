// Cross-check of the two integrators on the flexible pendulum (E = 2.1e8 Pa, 8 elements): IDA
// (rtol 1e-8) and generalized-alpha (dt = 2.5e-4) agree on the tip to 1e-3 m over 1 s, and the
// tip chord lags the centre of mass by about 0.03 rad at t = 0.5 s.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "constraints/spherical_to_ground.hpp"
#include "engine/dynamics/generalized_alpha.hpp"
#include "engine/dynamics/ida_integrator.hpp"
#include "engine/model/kinematics.hpp"

namespace ancf {
namespace {

TEST(IntegratorCrossCheck, IdaAndGeneralizedAlphaAgreeOnTheFlexiblePendulum) {
  Model model;
  TaperedBeamSpec beam;
  beam.elements = 8;
  beam.material.E = 2.1e8;
  model.AddTaperedBeam(beam);
  model.AddConstraint(MakeSphericalToGround(0, Vec3::Zero()));
  model.AddGravity({Vec3(0.0, -9.81, 0.0), {}});
  const Assembly assembly(model);
  DynamicSettings dyn;
  dyn.t_end = 1.0;
  dyn.output_dt = 0.01;
  IdaSettings ida;
  ida.rtol = 1e-8;
  GeneralizedAlphaSettings alpha;
  alpha.dt = 2.5e-4;
  const Trajectory a = IntegrateIda(assembly, dyn, ida);
  const Trajectory b = IntegrateGeneralizedAlpha(assembly, dyn, alpha);
  ASSERT_TRUE(a.report.ok()) << a.report.message;
  ASSERT_TRUE(b.report.ok()) << b.report.message;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  const int tip = model.num_nodes() - 1;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_NEAR(a.samples[i].t, b.samples[i].t, 1e-12);
    worst = std::max(worst, (NodePosition(a.samples[i].q, tip) - NodePosition(b.samples[i].q, tip)).norm());
  }
  EXPECT_LT(worst, 1e-3) << "largest tip distance [m]";
  // Flexibility: at t = 0.5 s the chord to the tip trails the line to the centre of mass.
  const Sample& s = a.samples[50];
  const Vec3 tip_r = NodePosition(s.q, tip), com = CenterOfMass(model, s.q);
  const double lag = std::atan2(-com.y(), com.x()) - std::atan2(-tip_r.y(), tip_r.x());
  EXPECT_GT(lag, 0.015);
  EXPECT_LT(lag, 0.06);
}

}  // namespace
}  // namespace ancf
