// Scaling of the step cost with the model size (issue #8): a straight steel beam of N elements
// of 62.5 mm (20 mm square section), pinned at node 0 by a spherical joint (clamped for the
// static iteration), under gravity, for
// N = 16 ... 16384 and 1 or 2 threads (second argument). Measured per element ("per_element"):
//   Forces         Assembly::CalcForces (element kernels + scatter into the force vector)
//   Tangent        Assembly::AddTangent into the fixed CSC values (kernels + slot scatter)
//   TangentKernels the element tangents alone, no scatter: Tangent - TangentKernels is the
//                  assembly (scatter) cost
//   StaticNewton   one static Newton iteration: forces, tangent into the KKT values, KLU refactor,
//                  solve
//   IdaJacobian    one GGL residual and one GGL Jacobian, the work of an IDA Newton iteration
//                  with a fresh Jacobian
//   AlphaMatrix    one refactorization and solve of the generalized-alpha iteration matrix, by
//                  KLU or by the dense-block LU (third argument 0 or 1)
//   AlphaStep      one generalized-alpha step (default settings, dt = 1 ms), timed as the
//                  difference of 21-step and 1-step runs over 20
// "bytes_per_element": heap bytes of model + assembly (+ the solver's KKT values and KLU factors
// where it applies) per element, from mallinfo2.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "constraints/clamp.hpp"
#include "constraints/spherical_to_ground.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/assembly/threads.hpp"
#include "engine/dynamics/generalized_alpha.hpp"
#include "engine/dynamics/ggl_residual.hpp"
#include "engine/linalg/kkt_system.hpp"
#include "engine/linalg/klu_solver.hpp"

namespace {

constexpr double kElementLength = 0.0625;  // [m]

// Heap bytes in use: small blocks plus mmapped large ones.
std::size_t HeapBytes() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;
}

// clamped: a cantilever (the static case; pinned, the static stiffness would be singular).
std::unique_ptr<ancf::Model> Beam(int elements, bool clamped) {
  auto model = std::make_unique<ancf::Model>();
  ancf::TaperedBeamSpec spec;
  spec.elements = elements;
  spec.length = kElementLength * elements;
  spec.section = ancf::Section{0.02, 0.02, 0.02, 0.02};
  model->AddTaperedBeam(spec);
  if (clamped) {
    model->AddConstraint(ancf::MakeClamp(0, model->node_reference(0)));
  } else {
    model->AddConstraint(ancf::MakeSphericalToGround(0, ancf::Vec3::Zero()));
  }
  model->AddGravity({ancf::Vec3(0.0, -9.81, 0.0), {}});
  return model;
}

// Model and assembly for (N, threads), the heap bytes they took, and a deformed state.
struct Setup {
  std::unique_ptr<ancf::Model> model;
  std::unique_ptr<ancf::Assembly> assembly;
  std::size_t bytes = 0;
  Eigen::VectorXd q, v;
  explicit Setup(const benchmark::State& state, bool clamped = false) {
    const int n = static_cast<int>(state.range(0));
    ancf::SetElementThreads(static_cast<int>(state.range(1)));
    const std::size_t before = HeapBytes();
    model = Beam(n, clamped);
    assembly = std::make_unique<ancf::Assembly>(*model);
    bytes = HeapBytes() - before;
    q = model->reference();
    // A smooth bend (positions and slopes) so that every element is strained.
    for (int node = 0; node < model->num_nodes(); ++node) q(12 * node + 1) += 1e-3 * std::sin(0.1 * node);
    v = Eigen::VectorXd::Zero(q.size());
  }
  void Report(benchmark::State& state, std::size_t extra_bytes = 0) const {
    const double n = static_cast<double>(state.range(0));
    state.counters["per_element"] =
        benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    state.counters["bytes_per_element"] = static_cast<double>(bytes + extra_bytes) / n;
    state.counters["threads"] = assembly->threads();
  }
};

void BM_Forces(benchmark::State& state) {
  const Setup s(state);
  Eigen::VectorXd Q(s.q.size());
  for (auto _ : state) {
    s.assembly->CalcForces({}, s.q, s.v, Q);
    benchmark::DoNotOptimize(Q.data());
  }
  s.Report(state);
}

void BM_Tangent(benchmark::State& state) {
  const Setup s(state);
  std::vector<double> kvals(static_cast<std::size_t>(s.assembly->qq_pattern().nnz()));
  for (auto _ : state) {
    // As the solvers assemble it: every value assigned, nothing zeroed first.
    s.assembly->SetTangent({}, s.q, s.v, 1.0, 0.0, 0.0, kvals);
    benchmark::DoNotOptimize(kvals.data());
  }
  s.Report(state);
}

void BM_TangentKernels(benchmark::State& state) {
  const Setup s(state);
  const auto& elements = s.model->elements();
  for (auto _ : state) {
    for (const ancf::ModelElement& e : elements) {
      ancf::Vec24 qe, ve = ancf::Vec24::Zero();
      qe.head<12>() = s.q.segment<12>(12 * e.nodes[0]);
      qe.tail<12>() = s.q.segment<12>(12 * e.nodes[1]);
      ancf::Mat24 H = ancf::Mat24::Zero();
      e.element.AddTangent(qe, ve, 1.0, 0.0, H);
      benchmark::DoNotOptimize(H.data());
    }
  }
  s.Report(state);
}

void BM_StaticNewton(benchmark::State& state) {
  const Setup s(state, true);
  const ancf::Assembly& a = *s.assembly;
  const int n = a.num_q(), m = a.num_lambda();
  const std::size_t before = HeapBytes();
  const ancf::BlockSystem kkt(
      n + m, {{&a.qq_pattern(), 0, 0, false}, {&a.g_pattern(), n, 0, false}, {&a.g_pattern(), 0, n, true}});
  std::vector<double> gvals(static_cast<std::size_t>(a.g_pattern().nnz()));
  std::vector<double> values(static_cast<std::size_t>(kkt.pattern().nnz()));
  Eigen::VectorXd Q(n), rhs(n + m);
  ancf::KluSolver klu(kkt.pattern());
  const auto assemble = [&]() {
    a.CalcForces({}, s.q, s.v, Q);
    // As the statics' Jacobian: the tangent added straight into the KKT values.
    std::fill(values.begin(), values.end(), 0.0);
    a.AddTangent({}, s.q, s.v, 1.0, 0.0, 0.0, kkt.Placed(0, values));
    a.CalcConstraintJacobian({}, s.q, gvals);
    kkt.Scatter(1, 1.0, gvals, values);
    kkt.Scatter(2, 1.0, gvals, values);
  };
  assemble();
  if (!klu.Factor(values)) state.SkipWithError("singular KKT matrix");
  const std::size_t solver_bytes = HeapBytes() - before;
  for (auto _ : state) {
    assemble();
    if (!klu.Refactor(values)) state.SkipWithError("singular KKT matrix");
    rhs.head(n) = Q;
    rhs.tail(m).setZero();
    klu.Solve(rhs);
    benchmark::DoNotOptimize(rhs.data());
  }
  s.Report(state, solver_bytes);
}

void BM_AlphaMatrix(benchmark::State& state) {
  // The generalized-alpha iteration matrix of a 1 ms step, [M + beta h^2 K, G^T; G, 0], refactored
  // and solved once, by KLU (solver 0) or by the dense-block LU (solver 1).
  const Setup s(state);
  const ancf::Assembly& a = *s.assembly;
  const int n = a.num_q(), m = a.num_lambda();
  constexpr double kBetaH2 = 0.25e-6;  // beta h^2 [s^2]
  const std::size_t before = HeapBytes();
  ancf::KktSystem kkt(a.qq_pattern(), a.g_pattern(), ancf::RowScaling::kNone,
                      state.range(2) == 0 ? ancf::Factorization::kKlu : ancf::Factorization::kBlocks);
  std::vector<double> gvals(static_cast<std::size_t>(a.g_pattern().nnz()));
  a.AddTangent({}, s.q, s.v, kBetaH2, 0.0, 1.0, kkt.H());
  a.CalcConstraintJacobian({}, s.q, gvals);
  kkt.AddConstraintJacobian(gvals);
  std::vector<double> matrix(kkt.values().begin(), kkt.values().end());
  if (!kkt.Factor() || kkt.blocks_used() != (state.range(2) == 1)) state.SkipWithError("factorization failed");
  const std::size_t solver_bytes = HeapBytes() - before - matrix.capacity() * sizeof(double);
  Eigen::VectorXd rhs(n + m);
  for (auto _ : state) {
    // The block LU factorizes in place: the matrix written again first, as an assembly would
    // (not timed).
    state.PauseTiming();
    std::copy(matrix.begin(), matrix.end(), kkt.values().begin());
    state.ResumeTiming();
    if (!kkt.Refactor()) state.SkipWithError("factorization failed");
    rhs.setOnes();
    kkt.Solve(rhs);
    benchmark::DoNotOptimize(rhs.data());
  }
  s.Report(state, solver_bytes);
}

void BM_IdaJacobian(benchmark::State& state) {
  const Setup s(state);
  ancf::GglSystem ggl(*s.assembly);
  const int n = s.assembly->num_q();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(ggl.size()), yp = Eigen::VectorXd::Zero(ggl.size()), r(ggl.size());
  y.head(n) = s.q;
  std::vector<double> values(static_cast<std::size_t>(ggl.pattern().nnz()));
  for (auto _ : state) {
    ggl.Residual(0.0, y, yp, r);
    ggl.Jacobian(0.0, 1e3, y, values);
    benchmark::DoNotOptimize(r.data());
    benchmark::DoNotOptimize(values.data());
  }
  s.Report(state);
}

void BM_AlphaStep(benchmark::State& state) {
  // Steps timed per iteration: enough that the machine's noise over a run averages out.
  constexpr int kSteps = 20;
  const Setup s(state);
  ancf::GeneralizedAlphaSettings settings;
  settings.dt = 1e-3;
  ancf::IntegratorStats stats[2];
  const auto run = [&](int steps, ancf::IntegratorStats& st) {
    ancf::DynamicSettings dyn;
    dyn.t_end = steps * settings.dt;
    dyn.output_dt = dyn.t_end;
    const auto start = std::chrono::steady_clock::now();
    const ancf::Trajectory tr = ancf::IntegrateGeneralizedAlpha(*s.assembly, dyn, settings);
    if (!tr.report.ok()) state.SkipWithError(tr.report.message.c_str());
    st = tr.stats;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // A run first, untimed: the process's first run pays for touching fresh memory (88 ms against
  // 33 ms for a 1-step run at N = 1024), which would be subtracted from the steps.
  run(1, stats[0]);
  for (auto _ : state) {
    const double one = run(1, stats[0]);
    const double many = run(1 + kSteps, stats[1]);
    state.SetIterationTime(std::max(many - one, 0.0) / kSteps);
  }
  s.Report(state);
  // The work of the timed steps, to count their kernels: force evaluations and matrices per step.
  state.counters["residuals_per_step"] =
      static_cast<double>(stats[1].residual_evaluations - stats[0].residual_evaluations) / kSteps;
  state.counters["matrices_per_step"] =
      static_cast<double>(stats[1].jacobian_evaluations - stats[0].jacobian_evaluations) / kSteps;
}

// N = 16 ... 16384 on a given number of threads.
template <int kThreads>
void Sizes(benchmark::internal::Benchmark* b) {
  for (int n : {16, 64, 256, 1024, 4096, 16384}) b->Args({n, kThreads});
  b->ArgNames({"N", "threads"});
}

// The same with the KKT solver as a third argument: 0 KLU, 1 the dense-block LU.
template <int kThreads>
void Solvers(benchmark::internal::Benchmark* b) {
  for (int n : {16, 64, 256, 1024, 4096, 16384}) {
    for (int solver : {0, 1}) b->Args({n, kThreads, solver});
  }
  b->ArgNames({"N", "threads", "solver"});
}

// Every one-thread run first: once an OpenMP team has run, later one-thread runs in the same
// process were measured up to 40 % slower on this machine kind.
#define ANCF_SCALING_BENCHMARKS(threads)                                              \
  BENCHMARK(BM_Forces)->Apply(Sizes<threads>)->Unit(benchmark::kMicrosecond);         \
  BENCHMARK(BM_Tangent)->Apply(Sizes<threads>)->Unit(benchmark::kMicrosecond);        \
  BENCHMARK(BM_TangentKernels)->Apply(Sizes<threads>)->Unit(benchmark::kMicrosecond); \
  BENCHMARK(BM_StaticNewton)->Apply(Sizes<threads>)->Unit(benchmark::kMillisecond);   \
  BENCHMARK(BM_AlphaMatrix)->Apply(Solvers<threads>)->Unit(benchmark::kMillisecond);  \
  BENCHMARK(BM_IdaJacobian)->Apply(Sizes<threads>)->Unit(benchmark::kMillisecond);    \
  BENCHMARK(BM_AlphaStep)->Apply(Sizes<threads>)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond)

ANCF_SCALING_BENCHMARKS(1);
ANCF_SCALING_BENCHMARKS(2);

}  // namespace

BENCHMARK_MAIN();
