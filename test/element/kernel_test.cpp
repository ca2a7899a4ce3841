// The element kernel's copies per instruction set (engine/element/kernel.hpp): each copy this
// CPU runs agrees with the SSE2 baseline to round-off and is deterministic, the straight
// element's sparse forms agree with the blocks, and ANCFDAE_ISA picks the copy of a process.
#include "engine/element/kernel.hpp"

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/element/beam_element.hpp"
#include "test/support/element_fixtures.hpp"
#include "test/support/run_command.hpp"

namespace ancf {
namespace {

// Relative agreement of two copies, of the largest magnitude of each output [-]: FMA
// contractions and other vector widths reorder the sums of 16 to 64 point terms, a few
// round-offs of the largest term each (measured: at most 5.3e-15 on the cases here, AVX2
// and AVX-512 against SSE2).
constexpr double kIsaAgreement = 1e-12;

struct Outputs {
  Vec24 f;
  Mat24 H;
  double U = 0.0;
  double min_det = 0.0;
};

Outputs Evaluate(const kernel::Kernel& k, const kernel::Element& el, const Vec24& e, const Vec24& v) {
  Outputs o;
  o.f.setZero();
  o.H.setZero();
  kernel::Request r;
  r.e = e.data();
  r.v = v.data();
  r.wK = 1.0;
  r.wC = 0.3;
  r.f = o.f.data();
  r.H = o.H.data();
  r.U = &o.U;
  o.min_det = k.evaluate(el, r);
  return o;
}

Outputs Evaluate(const kernel::Kernel& k, const BeamElement& el, const Vec24& e, const Vec24& v) {
  return Evaluate(k, el.KernelElement(), e, v);
}

const kernel::Kernel* Copy(std::string_view isa) {
  for (const kernel::Available& a : kernel::Kernels()) {
    if (a.kernel->isa == isa && a.runs) return a.kernel;
  }
  return nullptr;
}

std::vector<BeamElement> Elements() {
  std::vector<BeamElement> elements;
  const Section s = test::PaperSection();
  for (const Formulation formulation : {Formulation::kContinuum, Formulation::kEnhanced}) {
    for (const double damping : {0.0, 1e-3}) {
      for (const Taper taper : test::kAllTapers) {
        elements.emplace_back(test::StraightReference(0.5), s, Material{2.1e11, 0.3, 7850.0, damping}, taper,
                              Quadrature{}, formulation);
      }
      // A rule with a partly filled last block (5 x 3 x 2 = 30 points, 5 axis points).
      elements.emplace_back(test::StraightReference(0.5), s, Material{2.1e11, 0.3, 7850.0, damping}, Taper::kII,
                            Quadrature{5, 3, 2}, formulation);
    }
  }
  return elements;
}

double MaxAbs(const auto& x) { return x.cwiseAbs().maxCoeff(); }

TEST(ElementKernel, EveryCopyThisCpuRunsAgreesWithTheBaselineAndRepeatsItself) {
  const kernel::Kernel* baseline = Copy("sse2");
  if (baseline == nullptr) baseline = Copy("native");  // a native build has one copy
  ASSERT_NE(baseline, nullptr);
  std::mt19937 rng(7);
  int compared = 0;
  for (const BeamElement& el : Elements()) {
    const Vec24 e = test::Perturbed(el.reference(), 0.02, rng);
    const Vec24 v = test::Perturbed(Vec24::Zero(), 0.5, rng);
    const Outputs ref = Evaluate(*baseline, el, e, v);
    for (const kernel::Available& a : kernel::Kernels()) {
      if (!a.runs) continue;
      const kernel::Kernel& k = *a.kernel;
      const Outputs o = Evaluate(k, el, e, v);
      const Outputs again = Evaluate(k, el, e, v);
      EXPECT_TRUE(o.f == again.f && o.H == again.H && o.U == again.U) << k.isa << ": not deterministic";
      EXPECT_LE(MaxAbs(o.f - ref.f), kIsaAgreement * MaxAbs(ref.f)) << k.isa;
      EXPECT_LE(MaxAbs(o.H - ref.H), kIsaAgreement * MaxAbs(ref.H)) << k.isa;
      EXPECT_LE(std::abs(o.U - ref.U), kIsaAgreement * std::abs(ref.U)) << k.isa;
      EXPECT_LE(std::abs(o.min_det - ref.min_det), kIsaAgreement * std::abs(ref.min_det)) << k.isa;
      ++compared;
    }
  }
  EXPECT_GE(compared, static_cast<int>(Elements().size()));
}

// A straight element's gradients have exact zeros the kernel skips: on the beam axis
// (kernel::Element::straight_axis, the axis law in sparse form, elastic elements only) and at
// every point (straight_blocks, D0's packed term, also damped). Each sparse form alone and both
// give the same sums as the dense blocks, to the round-off of a different order, for every
// taper and rule (for the damped elements only straight_blocks matters). A rotated element has
// dense gradients in the global frame and keeps the blocks.
TEST(ElementKernel, TheStraightFormsAgreeWithTheBlocks) {
  std::mt19937 rng(11);
  const Material steel{2.1e11, 0.3, 7850.0, 0.0};
  int straight = 0;
  for (const BeamElement& el : Elements()) {
    if (el.formulation() != Formulation::kEnhanced) continue;
    const kernel::Element sparse = el.KernelElement();
    ASSERT_TRUE(sparse.straight_axis) << ToString(el.taper());
    ASSERT_TRUE(sparse.straight_blocks) << ToString(el.taper());
    const Vec24 e = test::Perturbed(el.reference(), 0.02, rng);
    const Vec24 v = test::Perturbed(Vec24::Zero(), 0.5, rng);
    for (const bool axis : {false, true}) {
      for (const bool blocks : {false, true}) {
        if (!axis && !blocks) continue;
        kernel::Element dense = sparse;
        if (axis) dense.straight_axis = false;
        if (blocks) dense.straight_blocks = false;
        const Outputs a = Evaluate(kernel::ActiveKernel(), sparse, e, v);
        const Outputs b = Evaluate(kernel::ActiveKernel(), dense, e, v);
        const std::string what = std::string(ToString(el.taper())) + (axis ? " axis" : "") + (blocks ? " blocks" : "");
        EXPECT_LE(MaxAbs(a.f - b.f), kIsaAgreement * MaxAbs(b.f)) << what;
        EXPECT_LE(MaxAbs(a.H - b.H), kIsaAgreement * MaxAbs(b.H)) << what;
        EXPECT_LE(std::abs(a.U - b.U), kIsaAgreement * std::abs(b.U)) << what;
        EXPECT_LE(std::abs(a.min_det - b.min_det), kIsaAgreement * std::abs(b.min_det)) << what;
      }
    }
    ++straight;
  }
  EXPECT_EQ(straight, 8);  // 3 tapers and the 5 x 3 x 2 rule, elastic and damped
  const Mat3 rotated = Eigen::AngleAxisd(0.3, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  const BeamElement tilted(test::StraightReference(0.5, Vec3::Zero(), rotated), test::PaperSection(), steel, Taper::kI,
                           Quadrature{}, Formulation::kEnhanced);
  EXPECT_FALSE(tilted.KernelElement().straight_axis);
  EXPECT_FALSE(tilted.KernelElement().straight_blocks);
}

TEST(ElementKernel, TheActiveCopyIsTheBestThisCpuRuns) {
  if (std::getenv("ANCFDAE_ISA") != nullptr) GTEST_SKIP() << "ANCFDAE_ISA is set";
  const kernel::Kernel* best = nullptr;
  for (const kernel::Available& a : kernel::Kernels()) {
    if (a.runs && best == nullptr) best = a.kernel;
  }
  ASSERT_NE(best, nullptr);
  EXPECT_EQ(&kernel::ActiveKernel(), best);
  EXPECT_EQ(kernel::KernelDescription().substr(0, best->isa.size()), best->isa);
}

// The variable reaches the executables: --version and --verbose name the copy, a bad value is
// bad input in one line naming ANCFDAE_ISA.
TEST(ElementKernel, AncfdaeIsaChoosesTheCopyOfAnExecutable) {
  for (const kernel::Available& a : kernel::Kernels()) {
    const std::string isa(a.kernel->isa);
    ::setenv("ANCFDAE_ISA", isa.c_str(), 1);
    const test::CommandResult r = test::RunExecutable("element", "--version");
    if (a.runs) {
      EXPECT_EQ(r.exit_code, 0) << isa << ": " << r.err;
      EXPECT_NE(r.out.find("element kernel " + isa + " (of "), std::string::npos) << r.out;
      const test::CommandResult verbose = test::RunExecutable("pendulum", "--t-end 0.01 --quiet --verbose");
      EXPECT_EQ(verbose.exit_code, 0) << verbose.err;
      EXPECT_NE(verbose.err.find("pendulum: element kernel " + isa + " (of "), std::string::npos) << verbose.err;
    } else {
      EXPECT_EQ(r.exit_code, 2) << isa;
      EXPECT_NE(r.err.find("ANCFDAE_ISA = " + isa + ": this CPU does not run"), std::string::npos) << r.err;
    }
  }
  ::setenv("ANCFDAE_ISA", "avx1024", 1);
  const test::CommandResult bad = test::RunExecutable("element", "");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("element: error: ANCFDAE_ISA = avx1024: no such kernel; must be auto or one of "),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.err.find('\n'), bad.err.size() - 1) << "one line expected: " << bad.err;
  ::setenv("ANCFDAE_ISA", "auto", 1);
  EXPECT_EQ(test::RunExecutable("element", "--version").exit_code, 0);
  ::unsetenv("ANCFDAE_ISA");
}

}  // namespace
}  // namespace ancf
