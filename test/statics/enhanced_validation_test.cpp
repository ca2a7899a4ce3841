// The enhanced continuum mechanics formulation against beam theory at nu != 0 (issue #6):
// the Princeton beam (aluminium, L = 0.508 m, 20 elements, clamped at x = 0) in tension, under
// a tip load, under self-weight and in torsion; the continuum element locks on the same cases.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "constraints/clamp.hpp"
#include "engine/model/kinematics.hpp"
#include "engine/statics/statics.hpp"

namespace ancf {
namespace {

constexpr double kE = 71.7e9, kNu = 0.33, kRho = 2810.0, kL = 0.508;
constexpr double kThin = 3.175e-3, kWide = 12.7e-3;
// Issue #6: each case within 1 % of beam theory with the enhanced formulation.
constexpr double kBeamTheoryTolerance = 1e-2;

struct Tip {
  Vec3 u;
  Vec3 rotation;
};

Tip Solve(Formulation formulation, double nu, const Section& section, const Vec3& F, const Vec3& M, const Vec3& g) {
  Model model;
  TaperedBeamSpec beam;
  beam.length = kL;
  beam.elements = 20;
  beam.section = section;
  beam.material = Material{kE, nu, kRho, 0.0};
  beam.formulation = formulation;
  model.AddTaperedBeam(beam);
  const int tip = model.num_nodes() - 1;
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  if (!F.isZero(0.0)) model.AddNodalForce({tip, F, {}});
  if (!M.isZero(0.0)) model.AddNodalMoment({tip, M, {}});
  if (!g.isZero(0.0)) model.AddGravity({g, {}});
  const Assembly assembly(model);
  StaticSettings settings;
  settings.load_steps = 1;
  const StaticResult r = SolveStatics(assembly, settings);
  EXPECT_TRUE(r.report.ok()) << r.report.message;
  return {NodePosition(r.q, tip) - NodePosition(model.reference(), tip), NodeRotation(r.q, model.reference(), tip)};
}

const Section kFlat{kThin, kThin, kWide, kWide};     // 3.175 mm along y, 12.7 mm along z
const Section kUpright{kWide, kWide, kThin, kThin};  // 12.7 mm along y, 3.175 mm along z
const Section kSquare{kWide, kWide, kWide, kWide};

// Beam theory of the four cases.
double AxialPull() { return 10.0 * kL / (kE * kThin * kWide); }
double TipLoad() { return 10.0 * std::pow(kL, 3) / (3.0 * kE * kThin * std::pow(kWide, 3) / 12.0); }
double SelfWeight() {
  const double q = kRho * kThin * kWide * 9.80665, I = kWide * std::pow(kThin, 3) / 12.0;
  return q * std::pow(kL, 4) / (8.0 * kE * I);
}
double Twist() {
  const double G = kE / (2.0 * (1.0 + kNu)), J = 2.25 * std::pow(kWide / 2.0, 4);
  return 10.0 * kL / (G * J);
}

TEST(EnhancedFormulation, PrincetonBeamMatchesBeamTheoryWithinOnePercent) {
  const Formulation f = Formulation::kEnhanced;
  EXPECT_NEAR(Solve(f, kNu, kFlat, Vec3(10, 0, 0), Vec3::Zero(), Vec3::Zero()).u.x() / AxialPull(), 1.0,
              kBeamTheoryTolerance);
  EXPECT_NEAR(Solve(f, kNu, kFlat, Vec3(0, 0, 10), Vec3::Zero(), Vec3::Zero()).u.z() / TipLoad(), 1.0,
              kBeamTheoryTolerance);
  EXPECT_NEAR(-Solve(f, kNu, kUpright, Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -9.80665)).u.z() / SelfWeight(), 1.0,
              kBeamTheoryTolerance);
  EXPECT_NEAR(Solve(f, kNu, kSquare, Vec3::Zero(), Vec3(10, 0, 0), Vec3::Zero()).rotation.x() / Twist(), 1.0,
              kBeamTheoryTolerance);
}

TEST(EnhancedFormulation, ContinuumLocksInBendingAtTheRealPoissonRatio) {
  // Issue #6: the continuum element with nu = 0.33 is stiffer than beam theory by more than 20 %.
  const Formulation f = Formulation::kContinuum;
  EXPECT_LT(Solve(f, kNu, kFlat, Vec3(0, 0, 10), Vec3::Zero(), Vec3::Zero()).u.z() / TipLoad(), 0.8);
  EXPECT_LT(-Solve(f, kNu, kUpright, Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -9.80665)).u.z() / SelfWeight(), 0.8);
}

TEST(EnhancedFormulation, AgreesWithTheContinuumAtZeroPoissonRatio) {
  // With nu = 0 the Poisson part Dv vanishes and D0 equals the isotropic law except for the
  // shear factor k = 10/12 on the two axial shears, whose effect on a slender beam is of order
  // (h/L)^2: the tip deflections agree to 1e-3, not bitwise (the "identical" is exact
  // only for k = 1).
  const Vec3 F(0, 0, 10);
  const double enhanced = Solve(Formulation::kEnhanced, 0.0, kFlat, F, Vec3::Zero(), Vec3::Zero()).u.z();
  const double continuum = Solve(Formulation::kContinuum, 0.0, kFlat, F, Vec3::Zero(), Vec3::Zero()).u.z();
  EXPECT_NEAR(enhanced / continuum, 1.0, 1e-3);
  EXPECT_NE(enhanced, continuum);
}

}  // namespace
}  // namespace ancf
