// RunAnalysis: each analysis type gives what its solver gives when called directly, a dynamic
// analysis starts from given q0, v0, the settings are checked with the model file's keys, and a
// prestressed modal analysis whose statics fails reports that failure.
#include "engine/analysis/analysis.hpp"

#include <gtest/gtest.h>

#include "constraints/clamp.hpp"
#include "engine/base/errors.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// A clamped 4-element steel cantilever under a tip force.
Model Cantilever(double tip_force) {
  Model model;
  TaperedBeamSpec spec;
  spec.elements = 4;
  model.AddTaperedBeam(spec);
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  model.AddNodalForce({4, Vec3(0.0, tip_force, 0.0), {}});
  return model;
}

TEST(RunAnalysis, StaticIsSolveStatics) {
  const Model model = Cantilever(-100.0);
  const Assembly assembly(model);
  Analysis a;
  a.type = AnalysisType::kStatic;
  const AnalysisResult r = RunAnalysis(assembly, a);
  const StaticResult direct = SolveStatics(assembly, a.statics);
  ASSERT_TRUE(r.report().ok()) << r.report().message;
  EXPECT_EQ(r.statics.q, direct.q);
  EXPECT_EQ(r.statics.lambda, direct.lambda);
}

TEST(RunAnalysis, DynamicStartsFromTheGivenState) {
  // A free beam (no constraints, no loads) moving rigidly: q0 shifted, v0 a translation; every
  // integrator keeps the translation, so the first sample is the given state.
  Model model;
  TaperedBeamSpec spec;
  spec.elements = 2;
  model.AddTaperedBeam(spec);
  const Assembly assembly(model);
  for (Integrator integrator : {Integrator::kIda, Integrator::kHht}) {
    Analysis a;
    a.type = AnalysisType::kDynamic;
    a.integrator = integrator;
    a.dynamic.t_end = 0.01;
    a.dynamic.output_dt = 0.01;
    a.dynamic.q0 = model.reference();
    a.dynamic.v0 = Eigen::VectorXd::Zero(model.num_dofs());
    for (int node = 0; node < model.num_nodes(); ++node) {
      a.dynamic.q0(NodeDof(node, 1)) += 0.5;
      a.dynamic.v0(NodeDof(node, 0)) = 2.0;
    }
    const AnalysisResult r = RunAnalysis(assembly, a);
    ASSERT_TRUE(r.report().ok()) << ToString(integrator) << ": " << r.report().message;
    EXPECT_EQ(r.trajectory.samples.front().q, a.dynamic.q0);
    EXPECT_EQ(r.trajectory.samples.front().v, a.dynamic.v0);
    // After 0.01 s at 2 m/s the tip has moved 0.02 m along x (round-off of the integrators).
    const int tip = NodeDof(model.num_nodes() - 1, 0);
    EXPECT_NEAR(r.trajectory.samples.back().q(tip) - a.dynamic.q0(tip), 0.02, 1e-9) << ToString(integrator);
  }
}

TEST(RunAnalysis, ChecksTheSettingsWithTheirKeys) {
  Analysis a;
  a.type = AnalysisType::kDynamic;
  a.integrator = Integrator::kNewmark;
  a.dynamic.t_end = 0.1;
  a.alpha.dt = 0.5;
  try {
    Validate(a);
    FAIL() << "a step longer than the run was accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.key(), "dt");
    EXPECT_NE(std::string(e.what()).find("dt = 0.5 s: must be <= t_end - t0 = 0.1 s"), std::string::npos) << e.what();
  }
  a.type = AnalysisType::kModal;
  a.prestress = true;
  a.statics.load_steps = 0;
  try {
    Validate(a);
    FAIL() << "a prestress without load steps was accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.key(), "prestress.load_steps");
  }
}

TEST(RunAnalysis, FailedPrestressIsTheModalReport) {
  // A tip force that inverts the elements: the prestress fails, no modes are computed.
  const Model model = Cantilever(-1e12);
  const Assembly assembly(model);
  Analysis a;
  a.type = AnalysisType::kModal;
  a.prestress = true;
  a.statics.load_steps = 1;
  a.statics.min_step_fraction = 0.5;
  const AnalysisResult r = RunAnalysis(assembly, a);
  EXPECT_FALSE(r.report().ok());
  EXPECT_EQ(&r.report(), &r.statics.report);
  EXPECT_TRUE(r.modes.modes.empty());
  // About the reference it has its modes.
  a.prestress = false;
  EXPECT_TRUE(RunAnalysis(assembly, a).report().ok());
}

}  // namespace
}  // namespace ancf
