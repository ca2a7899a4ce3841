// No heap allocation in an evaluation (issue #8): the element kernels and the assembled forces
// and tangent run without malloc once the assembly exists. The test binary counts calls of
// malloc, calloc, realloc and the aligned allocators by interposing them over glibc's (the
// __libc_* entry points); under AddressSanitizer, which interposes them itself, the count is not
// available and the test is skipped.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "constraints/spherical_to_ground.hpp"
#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/assembly/equation_of_motion.hpp"
#include "engine/assembly/threads.hpp"
#include "engine/io/model_file.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define ANCFDAE_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ANCFDAE_COUNT_MALLOC 0
#endif
#endif
#if !defined(ANCFDAE_COUNT_MALLOC) && defined(__GLIBC__)
#define ANCFDAE_COUNT_MALLOC 1
#endif

#if ANCFDAE_COUNT_MALLOC
namespace {
thread_local long allocations = 0;
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  ++allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  ++allocations;
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++allocations;
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  ++allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  ++allocations;
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
}
#endif

namespace ancf {
namespace {

TEST(Allocation, KernelsAndAssembledEvaluationsDoNotAllocate) {
#if !ANCFDAE_COUNT_MALLOC
  GTEST_SKIP() << "malloc is interposed by the sanitizer runtime";
#else
  // One thread: the OpenMP runtime allocates its thread pool on first use.
  SetElementThreads(1);
  Model model;
  TaperedBeamSpec spec;
  spec.elements = 8;
  spec.material.damping = 1e-3;  // the damped (Voigt) path too
  model.AddTaperedBeam(spec);
  TaperedBeamSpec enhanced = spec;
  enhanced.name = "enhanced";
  enhanced.start = Vec3(0.0, 1.0, 0.0);
  enhanced.formulation = Formulation::kEnhanced;
  model.AddTaperedBeam(enhanced);
  model.AddConstraint(MakeSphericalToGround(0, Vec3::Zero()));
  model.AddGravity({Vec3(0.0, -9.81, 0.0), {}});
  const Assembly assembly(model);
  SetElementThreads(0);
  Eigen::VectorXd q = model.reference(), v = Eigen::VectorXd::Constant(q.size(), 0.1), Q(q.size());
  q(1) += 1e-3;
  std::vector<double> kvals(static_cast<std::size_t>(assembly.qq_pattern().nnz()));
  const BeamElement& element = model.elements().front().element;
  Vec24 e = element.reference(), f;
  Mat24 H = Mat24::Zero();
  // Warm-up: first calls may set up runtime state (OpenMP's thread-local data).
  ASSERT_TRUE(assembly.CalcForces({}, q, v, Q));
  ASSERT_TRUE(assembly.AddTangent({}, q, v, 1.0, 0.5, 2.0, kvals));
  long before = allocations;
  element.CalcInternalForce(e, f);
  element.AddTangent(e, Vec24::Zero(), 1.0, 0.0, H);
  EXPECT_EQ(allocations - before, 0) << "element kernels";
  before = allocations;
  ASSERT_TRUE(assembly.CalcForces({}, q, v, Q));
  EXPECT_EQ(allocations - before, 0) << "Assembly::CalcForces";
  before = allocations;
  ASSERT_TRUE(assembly.AddTangent({}, q, v, 1.0, 0.5, 2.0, kvals));
  EXPECT_EQ(allocations - before, 0) << "Assembly::AddTangent";
  before = allocations;
  ASSERT_TRUE(assembly.SetTangent({}, q, v, 1.0, 0.5, 2.0, kvals));
  ASSERT_TRUE(assembly.SetTangent({}, q, v, 0.0, 0.5, 2.0, kvals));
  EXPECT_EQ(allocations - before, 0) << "Assembly::SetTangent";
  // The constraint functions (evaluated in buffers on the stack) and the equation of motion.
  Eigen::VectorXd phi(assembly.num_lambda()), lambda = Eigen::VectorXd::Ones(assembly.num_lambda());
  std::vector<double> g(static_cast<std::size_t>(assembly.g_pattern().nnz()));
  EquationOfMotion eom(assembly);
  Eigen::VectorXd r(q.size());
  ASSERT_TRUE(eom.Evaluate({}, q, v));
  before = allocations;
  assembly.CalcPhi({}, q, phi);
  assembly.CalcGamma({}, q, v, phi);
  assembly.CalcConstraintJacobian({}, q, g);
  assembly.AddConstraintHessian({}, q, lambda, 1.0, kvals);
  EXPECT_EQ(allocations - before, 0) << "constraint functions";
  q(2) += 1e-4;  // a new state: G evaluated again
  before = allocations;
  ASSERT_TRUE(eom.Evaluate({}, q, v));
  eom.CalcResidual(1.0, v, lambda, r);
  ASSERT_TRUE(eom.AddTangent({}, q, v, lambda, 1.0, 0.5, 2.0, kvals));
  EXPECT_EQ(allocations - before, 0) << "EquationOfMotion";
  // The counter works: a vector allocates.
  const long control = allocations;
  auto probe = std::make_unique<std::vector<double>>(100);
  EXPECT_GT(allocations - control, 0);
#endif
}

// A mechanism steps without allocating: the slider-crank example (a crank and a slider as rigid
// bodies, a flexible rod, revolute, prismatic and driving joints) run twice as long allocates
// exactly as much with the built-in stepper and with IDA (one output sample each, so only steps
// differ). IDA's changing step sizes make KLU choose fresh pivots about once in 70
// refactorizations here; those factorizations reuse the memory of the previous one.
TEST(Allocation, AMechanismStepsWithoutAllocating) {
#if !ANCFDAE_COUNT_MALLOC
  GTEST_SKIP() << "malloc is interposed by the sanitizer runtime";
#else
  SetElementThreads(1);
  const ModelFile file = LoadModelFile(std::string(ANCFDAE_SOURCE_DIR) + "/examples/slider_crank.json");
  const BuiltModel built = BuildModel(file);
  const Assembly assembly(built.model);
  SetElementThreads(0);
  for (const Integrator integrator : {Integrator::kGeneralizedAlpha, Integrator::kHht, Integrator::kIda}) {
    Analysis analysis = file.analysis;
    analysis.integrator = integrator;
    analysis.dynamic.v0 = built.v0;
    analysis.dynamic.keep_samples = false;
    long counts[2] = {0, 0}, steps[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      analysis.dynamic.t_end = 0.02 * (k + 1);
      analysis.dynamic.output_dt = analysis.dynamic.t_end;
      const long before = allocations;
      const AnalysisResult result = RunAnalysis(assembly, analysis);
      counts[k] = allocations - before;
      ASSERT_EQ(result.report().status, SolveReport::Status::kSuccess) << result.report().message;
      steps[k] = result.trajectory.stats.steps;
    }
    EXPECT_GT(steps[1], steps[0] + 10) << ToString(integrator);
    EXPECT_EQ(counts[1], counts[0]) << ToString(integrator) << ": runs of " << steps[0] << " and " << steps[1]
                                    << " steps";
  }
#endif
}

}  // namespace
}  // namespace ancf
