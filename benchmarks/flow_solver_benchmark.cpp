// Cost of the finite-volume flow solver per cell: the second-order Euler residual and one implicit
// Newton-Krylov pseudo-time iteration (Jacobian assembly, block ILU(0), GMRES with matrix-free products),
// on a randomly distorted 3-D hexahedral block (24^3 cells), with 1 and 2 OpenMP threads. Counter:
// time_per_cell (per residual or per iteration). Baseline in the same run: the first-order residual.
//   build/bin/flow_solver_benchmark [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/pseudo_time_solver.hpp"

namespace {

using namespace wingrock::fullorder;

struct Problem {
  Mesh mesh;
  Gas gas;
  FlowVector w_inf{1.225, 25.0 * std::cos(0.35), 0.0, 25.0 * std::sin(0.35), 101325.0};
  std::vector<PatchBoundary> boundaries;
  std::vector<FlowVector> u;
};

Problem make_problem(int n) {
  BlockMeshSpec spec;
  spec.ni = spec.nj = spec.nk = n;
  Problem p{block_mesh(spec)};
  distort_block_interior(spec, p.mesh, 0.2, 1);
  for (const char* side : {"imin", "imax", "jmin", "jmax", "kmin", "kmax"}) p.boundaries.push_back({side, BoundaryKind::farfield});
  // A pressure pulse so that residuals and updates are not trivial.
  for (const Vec3& x : p.mesh.cell_centroids()) {
    FlowVector w = p.w_inf;
    const double r2 = (x[0] - 0.5) * (x[0] - 0.5) + (x[1] - 0.5) * (x[1] - 0.5) + (x[2] - 0.5) * (x[2] - 0.5);
    w[4] *= 1.0 + 0.01 * std::exp(-r2 / 0.02);
    p.u.push_back(conservative_from_primitive(w, p.gas.gamma));
  }
  return p;
}

void BM_Residual(benchmark::State& state, int order) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Problem p = make_problem(24);
  SpatialOptions options;
  options.order = order;
  FlowResidual residual(p.mesh, p.gas, p.w_inf, p.boundaries, options);
  std::vector<FlowVector> r(p.u.size());
  for (auto _ : state) {
    residual.evaluate(p.u, r);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["cells"] = p.mesh.num_cells();
  state.counters["time_per_cell"] = benchmark::Counter(
      static_cast<double>(p.mesh.num_cells()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ImplicitIteration(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Problem p = make_problem(24);
  FlowResidual residual(p.mesh, p.gas, p.w_inf, p.boundaries, SpatialOptions{});
  PseudoTimeOptions options;
  options.max_iterations = 1;
  options.cfl_start = 100.0;
  PseudoTimeSolver solver(residual, options);
  int linear = 0;
  for (auto _ : state) {
    std::vector<FlowVector> u = p.u;
    const PseudoTimeResult result = solver.solve(u);
    linear = result.history.empty() ? 0 : result.history.back().linear_iterations;
    benchmark::DoNotOptimize(u.data());
  }
  state.counters["cells"] = p.mesh.num_cells();
  state.counters["gmres_iterations"] = linear;
  state.counters["time_per_cell"] = benchmark::Counter(
      static_cast<double>(p.mesh.num_cells()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Residual, first_order, 1)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Residual, second_order, 2)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ImplicitIteration)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
