// Model building and validation: the tapered-beam builder (nodes, per-element taper, frames),
// time functions, the follower moment's load stiffness, and rejection of bad models.
#include "engine/model/model.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "constraints/all.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/kinematics.hpp"

namespace ancf {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TaperedBeamBuilder, PlacesNodesAndTapersEachElement) {
  Model model;
  TaperedBeamSpec spec;
  spec.elements = 4;
  spec.length = 2.0;
  spec.start = Vec3(1.0, 2.0, 3.0);
  spec.axis = Vec3(0.0, 0.0, 1.0);
  spec.y_axis = Vec3(1.0, 0.0, 0.0);
  spec.section = Section{0.01, 0.05, 0.02, 0.06};
  model.AddTaperedBeam(spec);
  ASSERT_EQ(model.num_nodes(), 5);
  EXPECT_EQ(model.num_dofs(), 60);
  EXPECT_LT((NodePosition(model.reference(), 2) - Vec3(1.0, 2.0, 4.0)).norm(), 1e-15);
  // Frame: axis, y, z = axis x y.
  EXPECT_LT((model.reference().segment<3>(NodeDof(3, kSlopeZ)) - Vec3(0.0, 1.0, 0.0)).norm(), 1e-15);
  // Element 1 spans x/L in [0.25, 0.5].
  const Section& s1 = model.elements()[1].element.section();
  EXPECT_NEAR(s1.a0, 0.02, 1e-15);
  EXPECT_NEAR(s1.a1, 0.03, 1e-15);
  EXPECT_NEAR(s1.b0, 0.03, 1e-15);
  EXPECT_NEAR(s1.b1, 0.04, 1e-15);
  EXPECT_EQ(model.elements()[1].nodes[0], 1);
  // Total mass = rho int a b dx.
  const double volume = 2.0 * (0.01 * 0.02 / 3 + (0.01 * 0.06 + 0.05 * 0.02) / 6 + 0.05 * 0.06 / 3);
  EXPECT_NEAR(model.mass(), 7850 * volume, 1e-12 * model.mass());
}

TEST(TaperedBeamBuilder, UniformBeamElementsShareTheirGaussPointData) {
  // A uniform straight beam away from the origin: every element is a translation of the first
  // and shares its data; its forces and tangent equal those of an element built on its own to
  // round-off. A tapered beam's elements differ, so none shares.
  Model model;
  TaperedBeamSpec spec;
  spec.elements = 6;
  spec.start = Vec3(3.0, -2.0, 1.0);
  spec.axis = Vec3(0.6, 0.8, 0.0);
  spec.y_axis = Vec3(-0.8, 0.6, 0.0);
  spec.section = Section{0.02, 0.02, 0.03, 0.03};
  model.AddTaperedBeam(spec);
  TaperedBeamSpec tapered;
  tapered.name = "tapered";
  tapered.elements = 3;
  model.AddTaperedBeam(tapered);
  const auto& els = model.elements();
  for (int i = 1; i < 6; ++i) EXPECT_TRUE(els[i].element.SharesDataWith(els[0].element)) << i;
  EXPECT_FALSE(els[6].element.SharesDataWith(els[0].element));
  EXPECT_FALSE(els[7].element.SharesDataWith(els[6].element));
  const BeamElement& last = els[5].element;
  const BeamElement own(last.reference(), last.section(), last.material(), last.taper(), last.quadrature());
  EXPECT_FALSE(own.SharesDataWith(last));
  Vec24 e = last.reference();
  for (int i = 0; i < kElementDofs; ++i) e(i) += 1e-3 * std::sin(1.0 + i);
  Vec24 f_shared, f_own;
  Mat24 K_shared = Mat24::Zero(), K_own = Mat24::Zero();
  last.CalcInternalForce(e, f_shared);
  own.CalcInternalForce(e, f_own);
  last.AddTangent(e, Vec24::Zero(), 1.0, 0.0, K_shared);
  own.AddTangent(e, Vec24::Zero(), 1.0, 0.0, K_own);
  // Round-off of the reference geometry: the nodes lie about 4 m from the origin, elements 1/6 m.
  constexpr double kRoundoff = 1e-10;
  EXPECT_LT((f_shared - f_own).cwiseAbs().maxCoeff(), kRoundoff * f_own.cwiseAbs().maxCoeff());
  EXPECT_LT((K_shared - K_own).cwiseAbs().maxCoeff(), kRoundoff * K_own.cwiseAbs().maxCoeff());
  EXPECT_EQ(last.mass(), els[0].element.mass());
  // Translated refuses what is not a translation.
  Vec24 bent = last.reference();
  bent(4) += 0.1;
  EXPECT_FALSE(last.IsTranslationOf(bent));
  EXPECT_THROW(last.Translated(bent), std::invalid_argument);
}

TEST(TaperedBeamBuilder, OrthogonalizesTheSectionAxis) {
  Model model;
  TaperedBeamSpec spec;
  spec.y_axis = Vec3(0.6, 0.8, 0.0);
  model.AddTaperedBeam(spec);
  EXPECT_LT((model.reference().segment<3>(NodeDof(0, kSlopeY)) - Vec3(0.0, 1.0, 0.0)).norm(), 1e-15);
}

TEST(ModelValidation, RejectsBadBeamsAndModels) {
  auto beam_error = [](auto change) {
    return ErrorOf([&] {
      Model model;
      TaperedBeamSpec spec;
      change(spec);
      model.AddTaperedBeam(spec);
    });
  };
  EXPECT_NE(beam_error([](TaperedBeamSpec& s) { s.elements = 0; }).find("elements = 0"), std::string::npos);
  EXPECT_NE(beam_error([](TaperedBeamSpec& s) { s.length = -1; }).find("length = -1 m"), std::string::npos);
  // Directions are normalized (a model file gives any nonzero one); zero and non-finite ones are
  // rejected.
  EXPECT_NE(beam_error([](TaperedBeamSpec& s) { s.axis = Vec3(0, 0, 0); }).find("axis = (0,0,0)"), std::string::npos);
  EXPECT_NE(beam_error([](TaperedBeamSpec& s) { s.y_axis = Vec3(0, std::nan(""), 0); }).find("y_axis = (0,nan,0)"),
            std::string::npos);
  EXPECT_EQ(beam_error([](TaperedBeamSpec& s) { s.axis = Vec3(2, 0, 0); }), "");
  {
    Model scaled, unit;
    TaperedBeamSpec spec;
    unit.AddTaperedBeam(spec);
    spec.axis = Vec3(2, 0, 0);
    spec.y_axis = Vec3(0, 0.5, 0);
    scaled.AddTaperedBeam(spec);
    EXPECT_EQ(scaled.reference(), unit.reference());
    EXPECT_EQ(scaled.bodies()[0].spec.axis, Vec3::UnitX());
  }
  EXPECT_NE(beam_error([](TaperedBeamSpec& s) { s.y_axis = Vec3(1, 0, 0); }).find("parallel"), std::string::npos);
  EXPECT_NE(beam_error([](TaperedBeamSpec& s) { s.section.b1 = 0; }).find("b1 = 0 m"), std::string::npos);
  EXPECT_NE(beam_error([](TaperedBeamSpec& s) { s.material.nu = 0.5; }).find("nu = 0.5"), std::string::npos);

  EXPECT_NE(ErrorOf([] { Model().Validate(); }).find("no bodies"), std::string::npos);
  Model model;
  model.AddTaperedBeam(TaperedBeamSpec{});
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  model.AddConstraint(MakeSphericalToGround(7, Vec3::Zero()));
  EXPECT_NE(ErrorOf([&] { model.Validate(); }).find("node 7 does not exist"), std::string::npos);

  Model dup;
  dup.AddTaperedBeam(TaperedBeamSpec{});
  dup.AddConstraint(MakeClamp(1, dup.node_reference(1)));
  dup.AddConstraint(MakeClamp(1, dup.node_reference(1)));
  EXPECT_NE(ErrorOf([&] { dup.Validate(); }).find("duplicates constraint 0"), std::string::npos);

  Model load;
  load.AddTaperedBeam(TaperedBeamSpec{});
  load.AddNodalForce({5, Vec3(1, 0, 0), {}});
  EXPECT_NE(ErrorOf([&] { load.Validate(); }).find("nodal force 0: node 5"), std::string::npos);
  Model ramp;
  ramp.AddTaperedBeam(TaperedBeamSpec{});
  ramp.AddGravity({Vec3(0, -9.81, 0), TimeFunction::Ramp(1.0, 1.0)});
  EXPECT_NE(ErrorOf([&] { ramp.Validate(); }).find("t1 = 1 s: must be > t0 = 1 s"), std::string::npos);
}

TEST(TimeFunctions, ConstantAndRamp) {
  const TimeFunction c = TimeFunction::Constant(), r = TimeFunction::Ramp(1.0, 3.0);
  EXPECT_EQ(c.Value(-5.0), 1.0);
  EXPECT_EQ(c.Rate(2.0), 0.0);
  EXPECT_EQ(r.Value(0.5), 0.0);
  EXPECT_DOUBLE_EQ(r.Value(2.0), 0.5);
  EXPECT_EQ(r.Value(4.0), 1.0);
  EXPECT_DOUBLE_EQ(r.Rate(2.0), 0.5);
  EXPECT_EQ(r.Rate(3.5), 0.0);
  EXPECT_EQ(r.Describe(), "ramp(1,3)");
}

TEST(FollowerMoment, ForceDoesTheVirtualWorkOfARotationAndJacobianMatchesFiniteDifferences) {
  // A rotated, slightly sheared node frame.
  Vec9 s;
  s << 0.9, 0.3, 0.1, -0.25, 1.05, 0.05, 0.02, -0.1, 0.97;
  const Vec3 M(3.0, -2.0, 5.0);
  Vec9 Q;
  ASSERT_TRUE(CalcFollowerMomentForce(s, M, Q));
  // A rigid virtual rotation delta r_k = w x r_k does work M . w.
  const Vec3 w(0.1, 0.2, -0.3);
  double work = 0.0;
  for (int k = 0; k < 3; ++k) work += Q.segment<3>(3 * k).dot(w.cross(Vec3(s.segment<3>(3 * k))));
  EXPECT_NEAR(work, M.dot(w), 1e-12);
  // Jacobian against central differences (step 1e-6 on slopes of order one, relative 1e-8).
  Mat9 J;
  ASSERT_TRUE(CalcFollowerMomentJacobian(s, M, J));
  for (int j = 0; j < 9; ++j) {
    Vec9 sp = s, sm = s, Qp, Qm;
    sp(j) += 1e-6;
    sm(j) -= 1e-6;
    CalcFollowerMomentForce(sp, M, Qp);
    CalcFollowerMomentForce(sm, M, Qm);
    EXPECT_LT(((Qp - Qm) / 2e-6 - J.col(j)).cwiseAbs().maxCoeff(), 1e-8 * J.cwiseAbs().maxCoeff()) << j;
  }
  // An inverted frame is reported, not evaluated.
  Vec9 inverted = s;
  inverted.segment<3>(6) *= -1.0;
  EXPECT_FALSE(CalcFollowerMomentForce(inverted, M, Q));
}

}  // namespace
}  // namespace ancf
