// A 60 s free-to-roll simulation of the 2-state rig (delta80-demo model, alpha = 23 deg, released from
// rest at phi0 = 5 deg) with peak events, then attractor classification. Target: < 5 ms.
// BM_Simulate60s_SimulateDefault is what `wingrock simulate` does by default (ARKODE ERK Dormand-Prince
// 5(4), rtol 1e-5, atol 1e-9, a sample every duration / 5000); the others are CVODE BDF / Adams and a
// tolerance sweep. Baseline in the same run: 60 s of fixed-step RK4 at 1 ms on the same right-hand side
// (240k rhs calls, no error control), so ratios are meaningful on a loaded machine.
// Counter amplitude_rel_error: |amplitude / reference - 1| with the reference amplitude from CVODE BDF
// at rtol 1e-11, atol 1e-13 (computed once, outside the timed loops).

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "wingrock/dynamics/rig_system.hpp"
#include "wingrock/dynamics/time_integration.hpp"
#include "wingrock/rom/model_file.hpp"

namespace {

using namespace wingrock;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Setup {
  std::unique_ptr<dynamics::RigSystem> system;
  dynamics::Vector lambda, x0;
};

const Setup& demo_rig() {
  static const Setup setup = [] {
    rom::ModelDefinition def = rom::load_model_file(WINGROCK_SOURCE_DIR "/examples/models/delta80-demo.toml");
    Setup s;
    s.system = std::make_unique<dynamics::RigSystem>(def.rig, std::move(def.model), 23.0 * kDeg);
    s.lambda = s.system->default_parameters();
    s.x0 = s.system->rest_state(5.0 * kDeg, s.lambda);
    return s;
  }();
  return setup;
}

dynamics::IntegratorOptions integrator(dynamics::IntegrationMethod method, double output_interval, double rtol,
                                       double atol) {
  dynamics::IntegratorOptions options;
  options.method = method;
  options.output_interval = output_interval;
  options.relative_tolerance = rtol;
  options.absolute_tolerance = atol;
  return options;
}

double reference_amplitude() {
  static const double amplitude = [] {
    const Setup& s = demo_rig();
    const dynamics::Trajectory tr = dynamics::integrate(
        *s.system, s.x0, s.lambda, 60.0, integrator(dynamics::IntegrationMethod::bdf, 0.01, 1e-11, 1e-13));
    return dynamics::classify_attractor(tr).amplitude;
  }();
  return amplitude;
}

void simulate(benchmark::State& state, dynamics::IntegrationMethod method, double output_interval,
              double rtol = 1e-8, double atol = 1e-10) {
  const Setup& s = demo_rig();
  const double reference = reference_amplitude();
  const dynamics::IntegratorOptions options = integrator(method, output_interval, rtol, atol);
  dynamics::AttractorEstimate estimate;
  std::size_t samples = 0, peaks = 0;
  for (auto _ : state) {
    const dynamics::Trajectory tr = dynamics::integrate(*s.system, s.x0, s.lambda, 60.0, options);
    if (!tr.completed) state.SkipWithError(tr.message.c_str());
    estimate = dynamics::classify_attractor(tr);
    samples = tr.times.size();
    peaks = tr.peak_times.size();
    benchmark::DoNotOptimize(estimate);
  }
  state.counters["amplitude_deg"] = estimate.amplitude / kDeg;
  state.counters["amplitude_rel_error"] = std::abs(estimate.amplitude / reference - 1.0);
  state.counters["frequency_hz"] = estimate.frequency;
  state.counters["limit_cycle"] = estimate.kind == dynamics::AttractorKind::limit_cycle;
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["peaks"] = static_cast<double>(peaks);
}

void BM_Simulate60s_BDF_Output10ms(benchmark::State& state) { simulate(state, dynamics::IntegrationMethod::bdf, 0.01); }
void BM_Simulate60s_BDF_EveryStep(benchmark::State& state) { simulate(state, dynamics::IntegrationMethod::bdf, 0.0); }
void BM_Simulate60s_Adams_Output10ms(benchmark::State& state) {
  simulate(state, dynamics::IntegrationMethod::adams, 0.01);
}
// The default of `wingrock simulate`: ARKODE explicit Dormand-Prince 5(4) at rtol 1e-5, atol 1e-9, a
// sample every 60 s / 5000 = 12 ms.
void BM_Simulate60s_SimulateDefault(benchmark::State& state) {
  simulate(state, dynamics::IntegrationMethod::explicit_rk, 60.0 / 5000.0, 1e-5, 1e-9);
}
BENCHMARK(BM_Simulate60s_SimulateDefault)->Unit(benchmark::kMillisecond);
// ERK tolerance sweep: arg = -log10 rtol, atol = rtol / 1000, a sample every 10 ms.
void BM_Simulate60s_ERK(benchmark::State& state) {
  const double rtol = std::pow(10.0, -static_cast<double>(state.range(0)));
  simulate(state, dynamics::IntegrationMethod::explicit_rk, 0.01, rtol, rtol * 1e-3);
}
BENCHMARK(BM_Simulate60s_ERK)->DenseRange(5, 8)->Unit(benchmark::kMillisecond);

// Tolerance sweep: args = (method 0 bdf / 1 adams, -log10 rtol); atol = rtol / 100; every step stored.
void BM_Simulate60s_Tolerance(benchmark::State& state) {
  const double rtol = std::pow(10.0, -static_cast<double>(state.range(1)));
  simulate(state, state.range(0) ? dynamics::IntegrationMethod::adams : dynamics::IntegrationMethod::bdf, 0.0, rtol,
           rtol * 1e-2);
}

// Fixed-step classical RK4, h = 1 ms, over 60 s: the cost of a plain loop on the same rhs.
void BM_Rk4Baseline60s_1ms(benchmark::State& state) {
  const Setup& s = demo_rig();
  const int n = s.system->dimension();
  dynamics::Vector x(n), k1(n), k2(n), k3(n), k4(n), tmp(n);
  const double h = 1e-3;
  for (auto _ : state) {
    x = s.x0;
    for (int i = 0; i < 60000; ++i) {
      s.system->rhs(x, s.lambda, k1);
      tmp = x + 0.5 * h * k1;
      s.system->rhs(tmp, s.lambda, k2);
      tmp = x + 0.5 * h * k2;
      s.system->rhs(tmp, s.lambda, k3);
      tmp = x + h * k3;
      s.system->rhs(tmp, s.lambda, k4);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["final_phi_deg"] = x(0) / kDeg;
}

BENCHMARK(BM_Simulate60s_BDF_Output10ms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Simulate60s_BDF_EveryStep)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Simulate60s_Adams_Output10ms)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Simulate60s_Tolerance)->ArgsProduct({{0, 1}, {6, 7, 8, 10}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rk4Baseline60s_1ms)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
