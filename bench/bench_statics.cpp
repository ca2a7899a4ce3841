// Static solve timings: a uniform 20-element steel cantilever (1 m, 20 mm square) under a tip
// force in one load step (the Chrono comparison case of issue #8), and the paper's tapered beam
// under the large end moment of Fig. 1 (10 load steps), including model assembly.
#include <memory>

#include <benchmark/benchmark.h>

#include "constraints/clamp.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/statics/statics.hpp"

namespace {

void Solve(benchmark::State& state, const ancf::Section& section, const ancf::Vec3& force, const ancf::Vec3& moment,
           int load_steps) {
  const int elements = static_cast<int>(state.range(0));
  for (auto _ : state) {
    ancf::Model model;
    ancf::TaperedBeamSpec spec;
    spec.elements = elements;
    spec.section = section;
    spec.material.nu = 0.0;
    model.AddTaperedBeam(spec);
    const int tip = model.num_nodes() - 1;
    model.AddConstraint(ancf::MakeClamp(0, model.node_reference(0)));
    if (!force.isZero(0.0)) model.AddNodalForce({tip, force, {}});
    if (!moment.isZero(0.0)) model.AddNodalMoment({tip, moment, {}});
    const ancf::Assembly assembly(model);
    ancf::StaticSettings settings;
    settings.load_steps = load_steps;
    const ancf::StaticResult r = ancf::SolveStatics(assembly, settings);
    if (!r.report.ok()) state.SkipWithError(r.report.message.c_str());
    state.counters["newton"] = static_cast<double>(r.report.iterations);
  }
}

void BM_CantileverTipForce(benchmark::State& state) {
  Solve(state, ancf::Section{0.02, 0.02, 0.02, 0.02}, ancf::Vec3(0.0, -100.0, 0.0), ancf::Vec3::Zero(), 1);
}
void BM_TaperedLargeMoment(benchmark::State& state) {
  Solve(state, ancf::Section{0.01, 0.03, 0.01, 0.03}, ancf::Vec3::Zero(), ancf::Vec3(0.0, 0.0, 1000.0), 10);
}

BENCHMARK(BM_CantileverTipForce)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TaperedLargeMoment)->Arg(32)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
