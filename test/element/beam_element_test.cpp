// The tapered ANCF beam element: mass closed forms, zero force under rigid motion, analytic
// derivatives against finite differences, rigid-body null space, equality of the three taper
// variants on a uniform section, uniform axial stretch against St. Venant-Kirchhoff.
#include "engine/element/beam_element.hpp"

#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "test/support/element_fixtures.hpp"

namespace ancf {
namespace {

// Relative round-off bound for sums of O(100) terms (dimensionless).
constexpr double kRelRoundoff = 1e-12;
// Central-difference step on coordinates of order 1 (m for positions, - for slopes); the
// truncation error h^2 |f'''| and round-off eps |f| / h are both ~1e-10 relative.
constexpr double kFdStep = 1e-6;
// Relative tolerance of a finite-difference derivative on the entries of the order of the
// largest one (the 1e-6).
constexpr double kFdRelTolerance = 1e-6;

const Material kSteel{2.1e11, 0.3, 7850.0, 0.0};

double MaxAbs(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.cwiseAbs().maxCoeff(); }

// ---------------------------------------------------------------------------------------------
// Mass and gravity

TEST(BeamElementMass, UniformElementMatchesClosedForms) {
  // Uniform 1 m, 0.1 x 0.1 m steel element: m = rho A L.
  const double L = 1.0, a = 0.1, b = 0.1;
  const BeamElement el(test::StraightReference(L), Section{a, a, b, b}, kSteel, Taper::kII);
  const double m = kSteel.rho * a * b * L;
  const double Iy = a * a * a * b / 12.0;  // int y^2 dA, paired with the r_y functions
  const Mat8& M = el.mass_block();
  const double tol = kRelRoundoff * m;
  EXPECT_NEAR(el.mass(), m, tol);
  EXPECT_NEAR(M(0, 0), 13.0 / 35.0 * m, tol);
  EXPECT_NEAR(M(0, 1), 11.0 / 210.0 * m * L, tol);
  EXPECT_NEAR(M(1, 1), m * L * L / 105.0, tol);
  EXPECT_NEAR(M(0, 4), 9.0 / 70.0 * m, tol);
  EXPECT_NEAR(M(0, 5), -13.0 / 420.0 * m * L, tol);
  EXPECT_NEAR(M(1, 5), -m * L * L / 140.0, tol);
  EXPECT_NEAR(M(2, 2), kSteel.rho * Iy * L / 3.0, tol);
  EXPECT_NEAR(M(2, 6), kSteel.rho * Iy * L / 6.0, tol);
  EXPECT_NEAR(M(3, 3), kSteel.rho * a * b * b * b / 12.0 * L / 3.0, tol);
  // Slopes across the section do not couple to positions for a symmetric section.
  EXPECT_NEAR(M(0, 2), 0.0, tol);
  EXPECT_NEAR(M(2, 3), 0.0, tol);
}

TEST(BeamElementMass, TotalMassIsRhoTimesTaperedVolumeForAllVariants) {
  const Section s = test::PaperSection();
  const double L = 1.0;
  // int_0^1 a(xi) b(xi) dxi for linear a, b.
  const double volume = L * (s.a0 * s.b0 / 3.0 + (s.a0 * s.b1 + s.a1 * s.b0) / 6.0 + s.a1 * s.b1 / 3.0);
  for (Taper taper : test::kAllTapers) {
    const BeamElement el(test::StraightReference(L), s, kSteel, taper);
    Mat24 M;
    el.CalcMass(M);
    // A unit translation along y: u^T M u is the total mass.
    Vec24 u = Vec24::Zero();
    u(1) = u(13) = 1.0;
    EXPECT_NEAR(u.dot(M * u), kSteel.rho * volume, kRelRoundoff * kSteel.rho * volume) << ToString(taper);
    EXPECT_NEAR(el.mass(), 3.401666666666667, 1e-12) << "docs/validation.md 1.3: m = 3.40167 kg";
    // Symmetric positive definite.
    EXPECT_LT(MaxAbs(M - M.transpose()), kRelRoundoff * MaxAbs(M));
    Eigen::LLT<Mat24> llt(M);
    EXPECT_EQ(llt.info(), Eigen::Success) << ToString(taper);
  }
}

TEST(BeamElementMass, GravityIsShapeIntegralTimesG) {
  const Vec3 g(0.3, -9.81, 1.2);
  for (Taper taper : test::kAllTapers) {
    const BeamElement el(test::StraightReference(1.0), test::PaperSection(), kSteel, taper);
    Vec24 Q;
    el.CalcGravityForce(g, Q);
    for (int k = 0; k < 8; ++k) {
      for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(Q(3 * k + i), el.gravity_shape()(k) * g(i));
    }
    // Since s1 + s5 = 1: int rho s dV = M t with t the translation by g.
    Mat24 M;
    el.CalcMass(M);
    Vec24 t = Vec24::Zero();
    t.segment<3>(0) = g;
    t.segment<3>(12) = g;
    EXPECT_LT((M * t - Q).cwiseAbs().maxCoeff(), kRelRoundoff * Q.cwiseAbs().maxCoeff()) << ToString(taper);
  }
  // Uniform element: nodal forces m g / 2 and moments +-m L g / 12.
  const BeamElement uniform(test::StraightReference(2.0), Section{0.1, 0.1, 0.1, 0.1}, kSteel, Taper::kI);
  const double m = uniform.mass();
  const Vec8& s = uniform.gravity_shape();
  EXPECT_NEAR(s(0), m / 2, kRelRoundoff * m);
  EXPECT_NEAR(s(1), m * 2.0 / 12, kRelRoundoff * m);
  EXPECT_NEAR(s(2), 0.0, kRelRoundoff * m);
  EXPECT_NEAR(s(5), -m * 2.0 / 12, kRelRoundoff * m);
}

// ---------------------------------------------------------------------------------------------
// Internal force under rigid motion

TEST(BeamElementForce, VanishesInTheReferenceAndUnderRigidMotion) {
  std::mt19937 rng(5);
  const Section s = test::PaperSection();
  for (Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced})
    for (Taper taper : test::kAllTapers) {
      const Vec24 e0 = test::StraightReference(1.0);
      const BeamElement el(e0, s, kSteel, taper, Quadrature{}, formulation);
      // Bound scaled by E V / l: the force scale of a unit strain.
      const double bound = 1e-12 * kSteel.E * el.mass() / kSteel.rho / el.length();
      Vec24 f;
      el.CalcInternalForce(e0, f);
      EXPECT_LT(f.cwiseAbs().maxCoeff(), bound) << ToString(taper);
      EXPECT_LT(std::abs(el.StrainEnergy(e0)), bound * 1e-3) << ToString(taper);
      for (int trial = 0; trial < 5; ++trial) {
        const Vec24 e = test::RigidMotion(e0, test::RandomRotation(rng), Vec3(1.0, -2.0, 0.5));
        el.CalcInternalForce(e, f);
        EXPECT_LT(f.cwiseAbs().maxCoeff(), bound) << ToString(taper) << " trial " << trial;
        EXPECT_LT(std::abs(el.StrainEnergy(e)), bound * 1e-3);
      }
      // A rotated, translated reference is stress-free too.
      const BeamElement rotated(test::StraightReference(1.0, Vec3(1, 2, 3), test::RandomRotation(rng)), s, kSteel,
                                taper);
      rotated.CalcInternalForce(rotated.reference(), f);
      EXPECT_LT(f.cwiseAbs().maxCoeff(), bound) << ToString(taper);
    }
}

// ---------------------------------------------------------------------------------------------
// Analytic derivatives against central finite differences

TEST(BeamElementDerivatives, ForceIsGradientOfEnergyAndStiffnessIsJacobianOfForce) {
  std::mt19937 rng(9);
  for (Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced})
    for (Taper taper : test::kAllTapers) {
      const Vec24 e0 = test::StraightReference(0.8, Vec3(0.1, 0.2, 0.3), test::RandomRotation(rng));
      const BeamElement el(e0, test::PaperSection(), kSteel, taper, Quadrature{4, 3, 2}, formulation);
      const Vec24 e = test::Perturbed(e0, 0.05, rng);
      Vec24 f;
      Mat24 K;
      el.CalcInternalForce(e, f);
      el.CalcStiffness(e, K);
      Vec24 f_fd;
      Mat24 K_fd;
      for (int j = 0; j < kElementDofs; ++j) {
        Vec24 ep = e, em = e;
        ep(j) += kFdStep;
        em(j) -= kFdStep;
        f_fd(j) = (el.StrainEnergy(ep) - el.StrainEnergy(em)) / (2 * kFdStep);
        Vec24 fp, fm;
        el.CalcInternalForce(ep, fp);
        el.CalcInternalForce(em, fm);
        K_fd.col(j) = (fp - fm) / (2 * kFdStep);
      }
      EXPECT_LT((f_fd - f).cwiseAbs().maxCoeff(), kFdRelTolerance * f.cwiseAbs().maxCoeff()) << ToString(taper);
      EXPECT_LT(MaxAbs(K_fd - K), kFdRelTolerance * MaxAbs(K)) << ToString(taper);
      EXPECT_LT(MaxAbs(K - K.transpose()), kRelRoundoff * MaxAbs(K)) << ToString(taper);
    }
}

TEST(BeamElementDerivatives, DampingForceAndMatricesMatchFiniteDifferences) {
  std::mt19937 rng(21);
  Material damped = kSteel;
  damped.damping = 2e-3;
  for (Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced})
    for (Taper taper : test::kAllTapers) {
      const Vec24 e0 = test::StraightReference(1.0);
      const BeamElement el(e0, test::PaperSection(), damped, taper, Quadrature{}, formulation);
      const Vec24 e = test::Perturbed(e0, 0.03, rng);
      const Vec24 v = test::Perturbed(Vec24::Zero(), 0.5, rng);
      // d(f + f_d)/de and d(f_d)/dv from the kernel.
      Mat24 Ke = Mat24::Zero(), Cv = Mat24::Zero();
      el.AddTangent(e, v, 1.0, 0.0, Ke);
      el.AddTangent(e, v, 0.0, 1.0, Cv);
      Mat24 Ke_fd, Cv_fd;
      for (int j = 0; j < kElementDofs; ++j) {
        Vec24 ep = e, em = e, vp = v, vm = v;
        ep(j) += kFdStep;
        em(j) -= kFdStep;
        vp(j) += kFdStep;
        vm(j) -= kFdStep;
        Vec24 fp, fm;
        el.CalcForce(ep, v, fp);
        el.CalcForce(em, v, fm);
        Ke_fd.col(j) = (fp - fm) / (2 * kFdStep);
        el.CalcForce(e, vp, fp);
        el.CalcForce(e, vm, fm);
        Cv_fd.col(j) = (fp - fm) / (2 * kFdStep);
      }
      EXPECT_LT(MaxAbs(Ke_fd - Ke), kFdRelTolerance * MaxAbs(Ke)) << ToString(taper);
      EXPECT_LT(MaxAbs(Cv_fd - Cv), kFdRelTolerance * MaxAbs(Cv)) << ToString(taper);
      // Damping matrix = alpha times the material part: symmetric, and zero with v for a rigid rate.
      EXPECT_LT(MaxAbs(Cv - Cv.transpose()), kRelRoundoff * MaxAbs(Cv));
      // Weights combine linearly: H(wK, wC) = wK Ke + wC Cv.
      Mat24 H = Mat24::Zero();
      el.AddTangent(e, v, 0.25, 3.0, H);
      EXPECT_LT(MaxAbs(H - 0.25 * Ke - 3.0 * Cv), kRelRoundoff * MaxAbs(H));
    }
}

TEST(BeamElementDerivatives, KelvinVoigtDampingIsAlphaTimesTheMaterialTangent) {
  // Kelvin-Voigt: f_d(e, v) = alpha int B^T D B v dV is linear in v with d f_d / dv the material
  // part of the stiffness times alpha. In the reference configuration (S = 0, no geometric part)
  // that is alpha K(e0), with K from the undamped element (checked against its energy above).
  std::mt19937 rng(17);
  Material damped = kSteel;
  damped.damping = 1e-3;
  for (Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced})
    for (Taper taper : test::kAllTapers) {
      SCOPED_TRACE(std::string(ToString(formulation)) + " " + std::string(ToString(taper)));
      const Vec24 e0 = test::StraightReference(0.7, Vec3(0.0, 0.1, 0.0), test::RandomRotation(rng));
      const BeamElement elastic(e0, test::PaperSection(), kSteel, taper, Quadrature{5, 3, 3}, formulation);
      const BeamElement el(e0, test::PaperSection(), damped, taper, Quadrature{5, 3, 3}, formulation);
      const Vec24 v = test::Perturbed(Vec24::Zero(), 0.5, rng), zero = Vec24::Zero();
      Mat24 K0, C0 = Mat24::Zero();
      elastic.CalcStiffness(e0, K0);
      el.AddTangent(e0, v, 0.0, 1.0, C0);
      EXPECT_LT(MaxAbs(C0 - damped.damping * K0), kRelRoundoff * MaxAbs(C0));
      // At a deformed state: f(e, v) - f(e, 0) = C(e) v, and f(e, 0) is the elastic force.
      const Vec24 e = test::Perturbed(e0, 0.05, rng);
      Vec24 f_v, f_0, f_elastic;
      el.CalcForce(e, v, f_v);
      el.CalcForce(e, zero, f_0);
      elastic.CalcInternalForce(e, f_elastic);
      Mat24 C = Mat24::Zero();
      el.AddTangent(e, v, 0.0, 1.0, C);
      const Vec24 f_d = f_v - f_0;
      EXPECT_LT((f_d - C * v).cwiseAbs().maxCoeff(), kRelRoundoff * f_d.cwiseAbs().maxCoeff());
      EXPECT_LT((f_0 - f_elastic).cwiseAbs().maxCoeff(), kRelRoundoff * f_elastic.cwiseAbs().maxCoeff());
      // At zero velocity the d/de of the damped element is the elastic stiffness.
      Mat24 K_damped = Mat24::Zero(), K = Mat24::Zero();
      el.AddTangent(e, zero, 1.0, 0.0, K_damped);
      elastic.AddTangent(e, zero, 1.0, 0.0, K);
      EXPECT_LT(MaxAbs(K_damped - K), kRelRoundoff * MaxAbs(K));
    }
}

TEST(BeamElementDerivatives, UndampedElementHasNoVelocityTangent) {
  // d f / d v = 0 without damping: AddTangent(wK = 0, wC = 1) adds nothing, and says so.
  const Vec24 e0 = test::StraightReference(1.0);
  std::mt19937 rng(5);
  Material damped = kSteel;
  damped.damping = 1e-3;
  for (Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced}) {
    const BeamElement el(e0, test::PaperSection(), kSteel, Taper::kII, Quadrature{}, formulation);
    const BeamElement el_damped(e0, test::PaperSection(), damped, Taper::kII, Quadrature{}, formulation);
    EXPECT_FALSE(el.HasTangent(0.0, 1.0));
    EXPECT_TRUE(el.HasTangent(1.0, 0.0));
    EXPECT_TRUE(el_damped.HasTangent(0.0, 1.0));
    EXPECT_FALSE(el_damped.HasTangent(0.0, 0.0));
    const Vec24 e = test::Perturbed(e0, 0.03, rng), v = test::Perturbed(Vec24::Zero(), 0.5, rng);
    Mat24 H = Mat24::Constant(7.0);
    el.AddTangent(e, v, 0.0, 1.0, H);
    EXPECT_EQ(H, Mat24::Constant(7.0));
  }
}

TEST(BeamElementDerivatives, DampingForceVanishesForRigidVelocity) {
  Material damped = kSteel;
  damped.damping = 1e-2;
  const Vec24 e0 = test::StraightReference(1.0);
  const BeamElement el(e0, test::PaperSection(), damped, Taper::kIIConsistent);
  // Velocity of a rigid rotation with angular velocity w plus a translation rate.
  const Vec3 w(0.3, -1.0, 2.0), c(1.0, 0.0, -0.5);
  Vec24 v;
  for (int k = 0; k < 8; ++k)
    v.segment<3>(3 * k) = w.cross(Vec3(e0.segment<3>(3 * k))) + (k % 4 == 0 ? c : Vec3::Zero());
  Vec24 f;
  el.CalcForce(e0, v, f);
  EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-12 * kSteel.E * damped.damping * el.mass() / kSteel.rho);
}

// ---------------------------------------------------------------------------------------------
// Rigid-body null space

TEST(BeamElementStiffness, FreeElementHasExactlySixZeroEigenvalues) {
  const Section sections[] = {Section{0.02, 0.02, 0.02, 0.02}, test::PaperSection(), Section{0.05, 0.02, 0.01, 0.04}};
  for (const Section& s : sections) {
    for (Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced})
      for (Taper taper : test::kAllTapers) {
        const BeamElement el(test::StraightReference(1.0), s, kSteel, taper, Quadrature{}, formulation);
        Mat24 K;
        el.CalcStiffness(el.reference(), K);
        Eigen::SelfAdjointEigenSolver<Mat24> eig(K);
        const Vec24 ev = eig.eigenvalues();
        const double largest = ev.cwiseAbs().maxCoeff();
        // Rigid modes: round-off zeros (relative 1e-12); elastic modes: clearly positive.
        for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(ev(i)), 1e-12 * largest) << ToString(taper) << " i " << i;
        EXPECT_GT(ev(6), 1e-9 * largest) << ToString(taper) << " a0 " << s.a0;
      }
  }
}

// ---------------------------------------------------------------------------------------------
// Variants coincide on a uniform section

TEST(BeamElementVariants, IdenticalOnAUniformSection) {
  std::mt19937 rng(13);
  const Section uniform{0.02, 0.02, 0.04, 0.04};
  const Vec24 e0 = test::StraightReference(1.2);
  const Vec24 e = test::Perturbed(e0, 0.05, rng);
  const BeamElement ref(e0, uniform, kSteel, Taper::kI);
  Mat24 M_ref, K_ref;
  Vec24 f_ref;
  ref.CalcMass(M_ref);
  ref.CalcInternalForce(e, f_ref);
  ref.CalcStiffness(e, K_ref);
  for (Taper taper : {Taper::kII, Taper::kIIConsistent}) {
    const BeamElement el(e0, uniform, kSteel, taper);
    Mat24 M, K;
    Vec24 f;
    el.CalcMass(M);
    el.CalcInternalForce(e, f);
    el.CalcStiffness(e, K);
    EXPECT_LT(MaxAbs(M - M_ref), kRelRoundoff * MaxAbs(M_ref)) << ToString(taper);
    EXPECT_LT((f - f_ref).cwiseAbs().maxCoeff(), kRelRoundoff * f_ref.cwiseAbs().maxCoeff()) << ToString(taper);
    EXPECT_LT(MaxAbs(K - K_ref), kRelRoundoff * MaxAbs(K_ref)) << ToString(taper);
  }
  // On a tapered section they differ by far more than round-off (they are not aliases).
  const BeamElement t1(e0, test::PaperSection(), kSteel, Taper::kI), t2(e0, test::PaperSection(), kSteel, Taper::kII);
  Mat24 K1, K2;
  t1.CalcStiffness(e, K1);
  t2.CalcStiffness(e, K2);
  EXPECT_GT(MaxAbs(K1 - K2), 1e-6 * MaxAbs(K1));
}

// ---------------------------------------------------------------------------------------------
// Uniform axial stretch: F = diag(1 + eps, 1, 1)

Vec24 Stretched(const Vec24& e0, double eps) {
  Vec24 e = e0;
  for (int k = 0; k < 8; ++k) e(3 * k) *= 1.0 + eps;  // x components of positions and r_x
  return e;
}

TEST(BeamElementStretch, UniformSectionMatchesStVenantKirchhoff) {
  const double L = 1.5, a = 0.02, b = 0.03, eps = 0.01;
  const double A = a * b, V = A * L;
  const double lambda = kSteel.lambda(), mu = kSteel.mu();
  const double E11 = eps + 0.5 * eps * eps;
  for (Taper taper : test::kAllTapers) {
    const BeamElement el(test::StraightReference(L), Section{a, a, b, b}, kSteel, taper);
    const Vec24 e = Stretched(el.reference(), eps);
    // U = V (lambda + 2 mu) E11^2 / 2.
    const double U = 0.5 * V * (lambda + 2 * mu) * E11 * E11;
    EXPECT_NEAR(el.StrainEnergy(e), U, kRelRoundoff * 1e3 * U) << ToString(taper);
    Vec24 f;
    el.CalcInternalForce(e, f);
    // Axial nodal forces -+(1 + eps) S11 A; lateral stress S22 = S33 = lambda E11 acts on the
    // transverse slopes with int ds3/dy dV = int ds7/dy dV = V / 2.
    Vec24 expected = Vec24::Zero();
    const double N = (1 + eps) * (lambda + 2 * mu) * E11 * A;
    expected(0) = -N;
    expected(12) = N;
    expected(6 + 1) = expected(18 + 1) = lambda * E11 * V / 2;
    expected(9 + 2) = expected(21 + 2) = lambda * E11 * V / 2;
    EXPECT_LT((f - expected).cwiseAbs().maxCoeff(), 1e-9 * N) << ToString(taper) << "\n" << f.transpose();
    // Strain and stress at an arbitrary point.
    const StrainStress ss = el.CalcStrainStress(e, 0.3, 0.1, -0.2);
    EXPECT_NEAR(ss.strain(0, 0), E11, 1e-14);
    EXPECT_NEAR(ss.strain(1, 1), 0.0, 1e-14);
    EXPECT_NEAR(ss.stress(0, 0), (lambda + 2 * mu) * E11, 1e-12 * kSteel.E);
    EXPECT_NEAR(ss.stress(1, 1), lambda * E11, 1e-12 * kSteel.E);
  }
}

TEST(BeamElementStretch, TaperedExactVariantsIntegrateTheTaperedVolume) {
  const Section s = test::PaperSection();
  const double eps = 0.002, E11 = eps + 0.5 * eps * eps;
  for (Taper taper : {Taper::kI, Taper::kIIConsistent}) {
    const BeamElement el(test::StraightReference(1.0), s, kSteel, taper);
    const double V = el.mass() / kSteel.rho;
    const double U = 0.5 * V * (kSteel.lambda() + 2 * kSteel.mu()) * E11 * E11;
    EXPECT_NEAR(el.StrainEnergy(Stretched(el.reference(), eps)), U, 1e-10 * U) << ToString(taper);
  }
}

// ---------------------------------------------------------------------------------------------
// Enhanced formulation

TEST(BeamElementEnhanced, UniaxialStretchCarriesOnlyTheAxialPoissonCouplingOnTheAxis) {
  // Uniform stretch F = diag(1 + eps, 1, 1): D0 gives S11 = E E11 everywhere, Dv adds
  // (lambda + 2 mu - E) E11 on the axis, so U = V/2 [E + (lambda + 2 mu - E)] E11^2 = the
  // isotropic (lambda + 2 mu) value: the split is exact for a uniform strain.
  const double L = 1.5, a = 0.02, b = 0.03, eps = 0.01, E11 = eps + 0.5 * eps * eps;
  for (Taper taper : test::kAllTapers) {
    const BeamElement cont(test::StraightReference(L), Section{a, a, b, b}, kSteel, taper);
    const BeamElement enh(test::StraightReference(L), Section{a, a, b, b}, kSteel, taper, Quadrature{},
                          Formulation::kEnhanced);
    const Vec24 e = Stretched(enh.reference(), eps);
    EXPECT_NEAR(enh.StrainEnergy(e), cont.StrainEnergy(e), 1e-9 * cont.StrainEnergy(e)) << ToString(taper);
    EXPECT_NEAR(enh.StrainEnergy(e), 0.5 * a * b * L * (kSteel.lambda() + 2 * kSteel.mu()) * E11 * E11,
                1e-9 * enh.StrainEnergy(e));
  }
  EXPECT_EQ(ParseFormulation("enhanced"), Formulation::kEnhanced);
  EXPECT_THROW(ParseFormulation("reduced"), std::invalid_argument);
}

TEST(BeamElementEnhanced, PointStressIsD0PlusDvWithShearCorrectedTransverseShears) {
  // Homogeneous deformation F of a straight uniform element along x (reference gradient I):
  // E = (F^T F - I) / 2 everywhere.
  // D0 + Dv in Voigt form (material.hpp): normals lambda tr(E) + 2 mu E_aa, shears mu (23) and
  // k mu (12, 13) times the engineering strain 2 E_ab, k = 10 (1 + nu) / (12 + 11 nu).
  Mat3 F;
  F << 1.01, 0.004, -0.003, 0.002, 0.995, 0.006, -0.005, 0.001, 1.003;
  const Vec24 e0 = test::StraightReference(0.8);
  Vec24 e;
  for (int k = 0; k < 8; ++k) e.segment<3>(3 * k) = F * e0.segment<3>(3 * k);
  const BeamElement el(e0, Section{0.02, 0.02, 0.03, 0.03}, kSteel, Taper::kII, Quadrature{}, Formulation::kEnhanced);
  const StrainStress ss = el.CalcStrainStress(e, 0.4, 0.2, -0.1);
  const Mat3 E = 0.5 * (F.transpose() * F - Mat3::Identity());
  const double lambda = kSteel.lambda(), mu = kSteel.mu(), nu = kSteel.nu;
  const double k = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
  Mat3 S = lambda * E.trace() * Mat3::Identity() + 2.0 * mu * E;
  S(1, 2) = S(2, 1) = mu * 2.0 * E(1, 2);
  S(0, 2) = S(2, 0) = k * mu * 2.0 * E(0, 2);
  S(0, 1) = S(1, 0) = k * mu * 2.0 * E(0, 1);
  EXPECT_LT((ss.strain - E).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((ss.stress - S).cwiseAbs().maxCoeff(), 1e-12 * kSteel.E) << ss.stress << "\n\n" << S;
}

// ---------------------------------------------------------------------------------------------
// Invalid construction

TEST(BeamElementValidation, RejectsInvalidInputsNamingThem) {
  const Vec24 e0 = test::StraightReference(1.0);
  auto message = [&](const Vec24& ref, const Section& s, const Material& m, const Quadrature& q) -> std::string {
    try {
      BeamElement el(ref, s, m, Taper::kII, q);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(e0, Section{0.01, -0.03, 0.01, 0.03}, kSteel, {}).find("a1 = -0.03 m"), std::string::npos);
  EXPECT_NE(message(e0, test::PaperSection(), Material{2.1e11, 0.6, 7850, 0}, {}).find("nu = 0.6"), std::string::npos);
  EXPECT_NE(message(e0, test::PaperSection(), kSteel, Quadrature{4, 2, 9}).find("nz = 9"), std::string::npos);
  EXPECT_NE(message(test::StraightReference(0.0), test::PaperSection(), kSteel, {}).find("length = 0 m"),
            std::string::npos);
  Vec24 flipped = e0;
  flipped.segment<3>(6) *= -1.0;  // r_y reversed at node A: det J0 < 0 near xi = 0
  flipped.segment<3>(18) *= -1.0;
  EXPECT_NE(message(flipped, test::PaperSection(), kSteel, {}).find("det J0"), std::string::npos);
}

}  // namespace
}  // namespace ancf
