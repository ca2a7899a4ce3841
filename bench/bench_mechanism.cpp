// Whole runs and step costs of two models users run:
//   EnhancedPendulum  the pendulum scenario's beam of 1 m, 32 tapered elements (20 mm square
//                     section), pinned at its start, released horizontal under gravity, 1 s of
//                     HHT (alpha = -0.2, dt = 1 ms); second argument 0: continuum, 1: enhanced
//                     formulation. Wall time of the whole run, start-up included.
//   SliderCrankStep   examples/slider_crank.json (rigid crank and slider, ANCF rod, driven
//                     revolute, revolute and prismatic joints) with the integrator of the first
//                     argument (0 IDA, 1 generalized-alpha, 2 HHT) and the rod's elements as the
//                     second (generalized-alpha and HHT at the scenario's dt = 20 µs); per step ("per_step"), timed as
//                     the difference of runs to 4 ms and 2 ms, so the start-up drops out.
#include <algorithm>
#include <chrono>
#include <string>

#include <benchmark/benchmark.h>

#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/assembly/threads.hpp"
#include "engine/io/model_file.hpp"

namespace {

// The issue #8 pendulum: `pendulum --elements 32 --a0 0.02 --a1 0.02 --b0 0.02 --b1 0.02
// --integrator hht --alpha -0.2 --dt 1e-3 --t-end 1 --gravity 0,0,-9.81 [--formulation enhanced]`.
ancf::ModelFile Pendulum(ancf::Formulation formulation) {
  ancf::ModelFile f;
  ancf::TaperedBeamSpec beam;
  beam.name = "pendulum";
  beam.elements = 32;
  beam.section = ancf::Section{0.02, 0.02, 0.02, 0.02};
  beam.formulation = formulation;
  f.materials.push_back({"material", beam.material});
  f.bodies.push_back(ancf::BodyEntry::Beam(beam, "material"));
  ancf::JointEntry pin;
  pin.kind = "spherical";
  pin.name = "pin";
  pin.node = ancf::NodeRef::Start(beam.name);
  f.joints.push_back(pin);
  f.loads.push_back(ancf::LoadEntry::Vector("gravity", ancf::NodeRef::Ground(), ancf::Vec3(0.0, 0.0, -9.81)));
  ancf::Analysis& a = f.analysis;
  a.type = ancf::AnalysisType::kDynamic;
  a.integrator = ancf::Integrator::kHht;
  a.alpha.alpha = -0.2;
  a.alpha.dt = 1e-3;
  a.dynamic.t_end = 1.0;
  a.dynamic.output_dt = 0.01;
  return f;
}

void BM_EnhancedPendulum(benchmark::State& state) {
  ancf::SetElementThreads(1);
  const ancf::ModelFile file =
      Pendulum(state.range(0) != 0 ? ancf::Formulation::kEnhanced : ancf::Formulation::kContinuum);
  long iterations = 0;
  for (auto _ : state) {
    const ancf::BuiltModel built = ancf::BuildModel(file);
    const ancf::Assembly assembly(built.model);
    ancf::Analysis analysis = file.analysis;
    analysis.dynamic.v0 = built.v0;
    analysis.dynamic.keep_samples = false;
    const ancf::AnalysisResult result = ancf::RunAnalysis(assembly, analysis);
    if (!result.report().ok()) state.SkipWithError(result.report().message.c_str());
    iterations = result.trajectory.stats.newton_iterations;
  }
  state.counters["newton_iterations"] = static_cast<double>(iterations);
}

void BM_SliderCrankStep(benchmark::State& state) {
  ancf::SetElementThreads(1);
  ancf::ModelFile file = ancf::LoadModelFile(std::string(ANCFDAE_SOURCE_DIR) + "/examples/slider_crank.json");
  for (ancf::BodyEntry& body : file.bodies) {
    if (body.type == ancf::BodyType::kBeam) body.spec.elements = static_cast<int>(state.range(1));
  }
  constexpr ancf::Integrator kIntegrators[] = {ancf::Integrator::kIda, ancf::Integrator::kGeneralizedAlpha,
                                               ancf::Integrator::kHht};
  const ancf::BuiltModel built = ancf::BuildModel(file);
  const ancf::Assembly assembly(built.model);
  ancf::Analysis analysis = file.analysis;
  analysis.integrator = kIntegrators[state.range(0)];
  analysis.alpha.dt = 2e-5;  // [s] the slider_crank scenario's step
  analysis.dynamic.v0 = built.v0;
  analysis.dynamic.keep_samples = false;
  const auto run = [&](double t_end, long& steps) {
    analysis.dynamic.t_end = t_end;
    analysis.dynamic.output_dt = t_end;
    const auto start = std::chrono::steady_clock::now();
    const ancf::AnalysisResult result = ancf::RunAnalysis(assembly, analysis);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!result.report().ok()) state.SkipWithError(result.report().message.c_str());
    steps = result.trajectory.stats.steps;
    return seconds;
  };
  long short_steps = 0, long_steps = 0;
  for (auto _ : state) {
    const double two = run(2e-3, short_steps);
    const double four = run(4e-3, long_steps);
    state.SetIterationTime(std::max(four - two, 0.0));
  }
  const double steps = static_cast<double>(std::max(long_steps - short_steps, 1L));
  state.counters["per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["steps"] = steps;
}

BENCHMARK(BM_EnhancedPendulum)->Arg(0)->Arg(1)->ArgName("enhanced")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SliderCrankStep)
    ->ArgsProduct({{0, 1, 2}, {8, 32}})
    ->ArgNames({"integrator", "elements"})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
