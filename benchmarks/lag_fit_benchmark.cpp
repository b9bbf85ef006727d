// Lag-model output-error fit of 9 forced records x 2000 samples at one alpha (0.5 / 1 / 2 Hz x 5 / 10 /
// 20 deg, 500 Hz sampling, 1 % noise) plus a 17-point static sweep, generated from
// examples/models/delta80-lag.toml at alpha = 25 deg. Acceptance: the fit in < 2 s.
// Baselines in the same run: one double-precision simulation of all 9 records (the unit of the global
// search), and the counters of the fit (objective evaluations of the global search, Ceres residual and
// Jacobian evaluations), so that time / (evaluations x baseline) shows the overhead.

#include <benchmark/benchmark.h>

#include <numbers>
#include <string>
#include <vector>

#include "wingrock/identification/lag_fit.hpp"
#include "wingrock/identification/synthetic_records.hpp"
#include "wingrock/rom/model_file.hpp"

namespace {

using namespace wingrock;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Data {
  rom::ModelDefinition truth;
  std::vector<datasets::Record> records;
};

const Data& data() {
  static const Data d = [] {
    Data out{rom::load_model_file(std::string(WINGROCK_SOURCE_DIR) + "/examples/models/delta80-lag.toml"), {}};
    const auto& lag = dynamic_cast<const rom::LagModel&>(*out.truth.model);
    identification::SyntheticNoise noise;
    noise.noise_fraction = 0.01;
    noise.seed = 3;
    out.records.push_back(identification::synthesize_static_record(lag, out.truth.rig, 25.0 * kDeg,
                                                                   lag.cl_static().phi_grid(), noise));
    for (double f : {0.5, 1.0, 2.0})
      for (double a : {5.0, 10.0, 20.0}) {
        identification::ForcedRecordSpec spec;
        spec.alpha = 25.0 * kDeg;
        spec.amplitude = a * kDeg;
        spec.frequency = f;
        spec.sample_interval = 0.002;
        spec.duration = 1999 * spec.sample_interval;  // 2000 samples
        out.records.push_back(identification::synthesize_forced_record(lag, out.truth.rig, spec, noise));
      }
    return out;
  }();
  return d;
}

void fit(benchmark::State& state, bool fit_static) {
  const Data& d = data();
  identification::LagFitOptions options;
  options.fit_static = fit_static;
  identification::LagFitResult result;
  for (auto _ : state) {
    result = identification::fit_lag_model(d.records, d.truth.rig, options);
    benchmark::DoNotOptimize(result);
  }
  const identification::LagAlphaEstimate& e = result.estimates.front();
  state.counters["global_evals"] = e.global_evaluations;
  state.counters["ceres_iterations"] = e.polish_iterations;
  state.counters["ceres_residual_evals"] = e.residual_evaluations;
  state.counters["ceres_jacobian_evals"] = e.jacobian_evaluations;
  state.counters["tau1_ms"] = 1e3 * e.tau1.value;
  state.counters["tau2_ms"] = 1e3 * e.tau2.value;
  state.counters["Clp"] = e.clp.value;
  state.counters["samples"] = static_cast<double>(result.report.groups.front().observations);
}

void BM_LagFit(benchmark::State& state) { fit(state, true); }
void BM_LagFitStaticRowHeld(benchmark::State& state) { fit(state, false); }

// One simulation of the 9 forced records with fitted parameters, in double precision (what one
// objective evaluation of the global search costs, plus the record preparation done here per call).
void BM_LagSimulationOfAllRecords(benchmark::State& state) {
  const Data& d = data();
  const identification::LagFitResult result = identification::fit_lag_model(d.records, d.truth.rig);
  for (auto _ : state)
    for (const datasets::Record& r : d.records)
      if (r.kind == datasets::RecordKind::forced)
        benchmark::DoNotOptimize(identification::simulate_lag_record(result, r));
}

BENCHMARK(BM_LagFit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LagFitStaticRowHeld)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LagSimulationOfAllRecords)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
