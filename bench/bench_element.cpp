// Element kernel timings: internal force, and internal force plus tangent, per element and per
// taper variant, on the paper's tapered element at a deformed state (4 x 2 x 2 Gauss points).
#include <random>

#include <benchmark/benchmark.h>

#include "engine/element/beam_element.hpp"

namespace {

using ancf::Vec24;

ancf::BeamElement PaperElement(ancf::Taper taper, ancf::Formulation formulation = ancf::Formulation::kContinuum,
                               double damping = 0.0) {
  Vec24 e0 = Vec24::Zero();
  for (int node = 0; node < 2; ++node) {
    e0(12 * node) = node * 1.0;
    e0(12 * node + 3) = e0(12 * node + 7) = e0(12 * node + 11) = 1.0;
  }
  ancf::Material material;
  material.damping = damping;
  return ancf::BeamElement(e0, ancf::Section{0.01, 0.03, 0.01, 0.03}, material, taper, ancf::Quadrature{}, formulation);
}

Vec24 DeformedState(const ancf::BeamElement& el) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  Vec24 e = el.reference();
  for (int i = 0; i < 24; ++i) e(i) += u(rng);
  return e;
}

void BM_InternalForce(benchmark::State& state) {
  const ancf::BeamElement el = PaperElement(static_cast<ancf::Taper>(state.range(0)));
  const Vec24 e = DeformedState(el);
  Vec24 f;
  for (auto _ : state) {
    el.CalcInternalForce(e, f);
    benchmark::DoNotOptimize(f.data());
  }
  state.SetLabel(std::string(ancf::ToString(el.taper())));
}

// Force (CalcForce: elastic, plus Kelvin-Voigt damping at v when the material has it) and the
// tangent wK = 1, wC per iteration.
void ForceAndTangent(benchmark::State& state, const ancf::BeamElement& el, const Vec24& v, double wC) {
  const Vec24 e = DeformedState(el);
  Vec24 f;
  ancf::Mat24 K;
  for (auto _ : state) {
    el.CalcForce(e, v, f);
    K.setZero();
    el.AddTangent(e, v, 1.0, wC, K);
    benchmark::DoNotOptimize(f.data());
    benchmark::DoNotOptimize(K.data());
  }
}

void BM_ForceAndTangent(benchmark::State& state) {
  const ancf::BeamElement el = PaperElement(static_cast<ancf::Taper>(state.range(0)));
  ForceAndTangent(state, el, Vec24::Zero(), 0.0);
  state.SetLabel(std::string(ancf::ToString(el.taper())));
}

// The enhanced formulation (two laws, more Gram matrices), and the continuum with Kelvin-Voigt
// damping (force and both Jacobians), taper II.
void BM_EnhancedForceAndTangent(benchmark::State& state) {
  ForceAndTangent(state, PaperElement(ancf::Taper::kII, ancf::Formulation::kEnhanced), Vec24::Zero(), 0.0);
}

void BM_EnhancedInternalForce(benchmark::State& state) {
  const ancf::BeamElement el = PaperElement(ancf::Taper::kII, ancf::Formulation::kEnhanced);
  const Vec24 e = DeformedState(el);
  Vec24 f;
  for (auto _ : state) {
    el.CalcInternalForce(e, f);
    benchmark::DoNotOptimize(f.data());
  }
}

void BM_DampedForceAndTangent(benchmark::State& state) {
  ForceAndTangent(state, PaperElement(ancf::Taper::kII, ancf::Formulation::kContinuum, 1e-3), Vec24::Constant(0.1),
                  0.5);
}

BENCHMARK(BM_InternalForce)->DenseRange(0, 2);
BENCHMARK(BM_EnhancedInternalForce);
BENCHMARK(BM_EnhancedForceAndTangent);
BENCHMARK(BM_DampedForceAndTangent);
BENCHMARK(BM_ForceAndTangent)->DenseRange(0, 2);

}  // namespace

BENCHMARK_MAIN();
