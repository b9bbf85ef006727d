// Cost of the finite-volume flow solver per cell: the second-order Euler residual and one implicit
// Newton-Krylov pseudo-time iteration (Jacobian assembly, block ILU(0), GMRES with matrix-free products),
// on a randomly distorted 3-D hexahedral block (24^3 cells), with 1 and 2 OpenMP threads. Counter:
// time_per_cell (per residual or per iteration). Baseline in the same run: the first-order residual.
// SA-RANS: one loosely coupled iteration (Newton-Krylov mean-flow step with mu_t frozen, then the SA
// implicit step and mu_t) on the TMR flat plate 137x97 (13056 cells, M = 0.2, Re = 5e6/m) from the
// free stream, CFL 100, including solve()'s start-up (two residuals and the SA residual).
//   build/bin/flow_solver_benchmark [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/pseudo_time_solver.hpp"
#include "wingrock/fullorder/tmr_flat_plate_mesh.hpp"
#include "wingrock/fullorder/turbulence_model.hpp"
#include "wingrock/fullorder/viscous_flux.hpp"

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

// The TMR flat plate 137x97 with SA (M = 0.2, Re = 5e6 per metre), its z planes `sides`.
struct FlatPlate {
  Mesh mesh;
  Gas gas;
  FlowVector w_inf;
  std::unique_ptr<FlowResidual> residual;
  std::unique_ptr<TurbulenceModel> model;
};

FlatPlate make_flat_plate(BoundaryKind sides) {
  TmrFlatPlateSpec spec;
  spec.level = "137x97";
  FlatPlate p{tmr_flat_plate_mesh(spec)};
  const double temperature = 300.0, speed = 0.2 * std::sqrt(p.gas.gamma * p.gas.gas_constant * temperature);
  const double rho = 5.0e6 * laminar_viscosity(p.gas, temperature) / speed;
  p.w_inf = {rho, speed, 0.0, 0.0, rho * p.gas.gas_constant * temperature};
  const std::vector<PatchBoundary> b = {{"inflow", BoundaryKind::farfield},    {"outflow", BoundaryKind::farfield},
                                        {"top", BoundaryKind::farfield},       {"symmetry_ahead", BoundaryKind::symmetry},
                                        {"plate", BoundaryKind::no_slip_wall}, {"side_minus", sides},
                                        {"side_plus", sides}};
  SpatialOptions spatial;
  spatial.model = FlowModel::navier_stokes;
  spatial.limiter = false;
  p.residual = std::make_unique<FlowResidual>(p.mesh, p.gas, p.w_inf, b, spatial);
  p.model = make_turbulence_model("sa", *p.residual);
  return p;
}

// The RANS residual on the flat plate (Navier-Stokes with the SA eddy viscosity, second order, no
// limiter): the operation the matrix-free Krylov products repeat, so the solver's cost per product.
// Args: threads, z planes (0 symmetry, 1 empty: the 2-D treatment that skips their fluxes).
void BM_SaResidual(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  FlatPlate p = make_flat_plate(state.range(1) ? BoundaryKind::empty : BoundaryKind::symmetry);
  // A boundary-layer-like start (u growing from the wall), so gradients and viscous fluxes are not trivial.
  std::vector<FlowVector> u;
  for (const Vec3& x : p.mesh.cell_centroids()) {
    FlowVector w = p.w_inf;
    w[1] *= std::tanh(x[1] / 0.01);
    u.push_back(conservative_from_primitive(w, p.gas.gamma));
  }
  std::vector<FlowVector> r(u.size());
  for (auto _ : state) {
    p.residual->evaluate(u, r);
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["cells"] = p.mesh.num_cells();
  state.counters["time_per_cell"] = benchmark::Counter(
      static_cast<double>(p.mesh.num_cells()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// One loosely coupled SA iteration from the free stream (z planes symmetry, as first measured).
void BM_SaImplicitIteration(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  FlatPlate p = make_flat_plate(BoundaryKind::symmetry);
  PseudoTimeOptions options;
  options.max_iterations = 1;
  options.cfl_start = 100.0;
  options.gmres_restart = options.gmres_max_iterations = 40;
  PseudoTimeSolver solver(*p.residual, options);
  solver.set_turbulence(p.model.get());
  const std::vector<FlowVector> start(static_cast<std::size_t>(p.mesh.num_cells()),
                                      conservative_from_primitive(p.w_inf, p.gas.gamma));
  int linear = 0;
  for (auto _ : state) {
    std::vector<FlowVector> u = start;
    p.model->set_free_stream_state();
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
BENCHMARK(BM_SaResidual)->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SaImplicitIteration)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
// ==== Partitioned ILU(0) (block Jacobi across METIS parts, ILU(0) inside), 1 vs 2 threads and
// parts. ====
//   BM_PartitionedIlu/threads/parts: block ILU(0) factorization + one solve, time per cell, on the 24^3
//     problem above (cells renumbered so that each part is a contiguous range).
//   BM_PartitionedGmres/.../parts/cfl: GMRES iterations per linear solve (counter gmres_iterations) with the
//     solver's GMRES (Eigen's, restart 30) on the first-order Jacobian + V/(CFL dtau) of the problem, right
//     hand side the residual (the first Newton step), to a
//     relative residual of 1e-2 (the solver's default) and 1e-6: the convergence price of dropping the
//     couplings between parts.
//   BM_FaceJacobianAssembly/threads/mode: the face-Jacobian assembly, serial face loop (0) vs
//     assemble_faces_parallel (1).
#include <memory>
#include <string>

#include "../fullorder/src/krylov.hpp"  // the solver's own GMRES wrappers (private header), so the counts match it
#include "wingrock/fullorder/cell_partition.hpp"
#include "wingrock/fullorder/convective_flux.hpp"
#include "wingrock/fullorder/tmr_flat_plate_mesh.hpp"

namespace {

struct PartitionedSystem {
  Mesh mesh;
  CellPartition partition;  // in the renumbered mesh's cell numbering
  std::unique_ptr<FlowResidual> residual;
  std::unique_ptr<BlockSparseMatrix> jacobian;
  Eigen::VectorXd rhs;
};

// kind: "block24" (the 24^3 Euler problem above) or "flat_plate" (TMR 69x49, laminar Navier-Stokes at
// M 0.2, Re 5e6/m, uniform free stream with a no-slip plate: boundary-layer aspect ratios ~10^3).
std::unique_ptr<PartitionedSystem> make_partitioned_system(const std::string& kind, int parts, double cfl) {
  auto s = std::make_unique<PartitionedSystem>();
  Gas gas;
  FlowVector w_inf;
  std::vector<PatchBoundary> boundaries;
  SpatialOptions options;
  Mesh original;
  std::vector<FlowVector> u_original;
  if (kind == "block24") {
    Problem p = make_problem(24);
    original = std::move(p.mesh);
    w_inf = p.w_inf;
    boundaries = p.boundaries;
    u_original = p.u;
  } else {
    TmrFlatPlateSpec spec;
    spec.level = "69x49";
    original = tmr_flat_plate_mesh(spec);
    const double t = 300.0, mu = sutherland_viscosity(gas, t);
    const double v = 0.2 * std::sqrt(gas.gamma * gas.gas_constant * t), rho = 5e6 * mu / v;
    w_inf = {rho, v, 0.0, 0.0, rho * gas.gas_constant * t};
    for (const char* patch : {"inflow", "outflow", "top"}) boundaries.push_back({patch, BoundaryKind::farfield});
    boundaries.push_back({"plate", BoundaryKind::no_slip_wall});
    for (const char* patch : {"symmetry_ahead", "side_minus", "side_plus"}) boundaries.push_back({patch, BoundaryKind::symmetry});
    options.model = FlowModel::navier_stokes;
    u_original.assign(static_cast<std::size_t>(original.num_cells()), conservative_from_primitive(w_inf, gas.gamma));
  }
  const CellPartition partition = partition_cells(original, parts);
  const CellRenumbering numbering = contiguous_part_numbering(partition);
  s->mesh = renumber_cells(original, numbering);
  s->partition.num_parts = parts;
  s->partition.part_of_cell.resize(partition.part_of_cell.size());
  std::vector<FlowVector> u(u_original.size());
  for (std::size_t c = 0; c < u.size(); ++c) {
    const auto n = static_cast<std::size_t>(numbering.new_of_old[c]);
    s->partition.part_of_cell[n] = partition.part_of_cell[c];
    u[n] = u_original[c];
  }
  s->residual = std::make_unique<FlowResidual>(s->mesh, gas, w_inf, boundaries, options);
  std::vector<FlowVector> r(u.size());
  std::vector<double> radii(u.size());
  s->residual->evaluate(u, r);
  s->residual->spectral_radii(radii);
  s->jacobian = std::make_unique<BlockSparseMatrix>(s->mesh);
  s->residual->add_jacobian(*s->jacobian);
  for (Index c = 0; c < s->mesh.num_cells(); ++c) s->jacobian->add_to_diagonal(c, radii[static_cast<std::size_t>(c)] / cfl);
  s->rhs.resize(static_cast<Eigen::Index>(5 * u.size()));
  for (std::size_t c = 0; c < u.size(); ++c)
    for (int k = 0; k < kFlowVariables; ++k)
      s->rhs[static_cast<Eigen::Index>(5 * c) + k] = -r[c][static_cast<std::size_t>(k)];
  return s;
}

void BM_PartitionedIlu(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const int parts = static_cast<int>(state.range(1));
  const auto s = make_partitioned_system("block24", parts, 100.0);
  BlockIlu0 ilu;
  std::vector<double> x(static_cast<std::size_t>(s->rhs.size()));
  for (auto _ : state) {
    ilu.factorize(*s->jacobian, s->partition.part_of_cell);
    ilu.solve({s->rhs.data(), x.size()}, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["cells"] = s->mesh.num_cells();
  state.counters["time_per_cell"] = benchmark::Counter(
      static_cast<double>(s->mesh.num_cells()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_PartitionedGmres(benchmark::State& state, const std::string& kind, double tolerance) {
  omp_set_num_threads(2);
  const int parts = static_cast<int>(state.range(0));
  const double cfl = static_cast<double>(state.range(1));
  const auto s = make_partitioned_system(kind, parts, cfl);
  BlockIlu0 ilu;
  ilu.factorize(*s->jacobian, s->partition.part_of_cell);
  const BlockSparseMatrix& a = *s->jacobian;
  detail::BlockOperator op(s->rhs.size(), [&](std::span<const double> x, std::span<double> y) { a.multiply(x, y); });
  int iterations = 0;
  double error = 0.0;
  for (auto _ : state) {
    Eigen::GMRES<detail::BlockOperator, detail::BlockIluPreconditioner> gmres;
    gmres.set_restart(30);
    gmres.setMaxIterations(600);
    gmres.setTolerance(tolerance);
    gmres.compute(op);
    gmres.preconditioner().set(&ilu);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(s->rhs.size());
    x = gmres.solveWithGuess(s->rhs, x);
    iterations = static_cast<int>(gmres.iterations());
    error = gmres.error();
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["cells"] = s->mesh.num_cells();
  state.counters["gmres_iterations"] = iterations;
  state.counters["relative_residual"] = error;
  state.counters["interface_faces"] = static_cast<double>(partition_interface_faces(s->mesh, s->partition).size());
}

// Face-Jacobian assembly as FlowResidual::add_jacobian does it (forward differences of the Roe flux in the 5
// conservative variables of each side, first order, farfield ghost = free stream on boundary faces), on
// the 24^3 problem: the serial face loop adding directly (mode 0, today's structure) vs
// assemble_faces_parallel (mode 1). Args: threads, mode.
void BM_FaceJacobianAssembly(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const bool parallel = state.range(1) == 1;
  Problem p = make_problem(24);
  const Gas gas;
  std::vector<FlowVector> w(p.u.size());
  for (std::size_t c = 0; c < w.size(); ++c) w[c] = primitive_from_conservative(p.u[c], gas.gamma);
  const ConvectiveFluxOptions flux_options;
  const Mesh& mesh = p.mesh;
  const Index ni = mesh.num_interior_faces();
  using S = FaceBlockList::Side;
  auto face_blocks = [&](Index f, auto&& add) {
    const Vec3& s = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
    const double area = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    const Vec3 n{s[0] / area, s[1] / area, s[2] / area};
    const FlowVector& wl = w[static_cast<std::size_t>(mesh.face_owner(f))];
    const FlowVector& wr = f < ni ? w[static_cast<std::size_t>(mesh.face_neighbour(f))] : p.w_inf;
    const FlowVector f0 = roe_flux(wl, wr, n, 0.0, gas.gamma, flux_options);
    auto derivative = [&](bool left) {
      FlowBlock d{};
      const FlowVector u = conservative_from_primitive(left ? wl : wr, gas.gamma);
      for (int k = 0; k < kFlowVariables; ++k) {
        FlowVector up = u;
        const double h = 1e-7 * std::max(std::abs(u[static_cast<std::size_t>(k)]), 1.0);
        up[static_cast<std::size_t>(k)] += h;
        const FlowVector wp = primitive_from_conservative(up, gas.gamma);
        const FlowVector fp = left ? roe_flux(wp, wr, n, 0.0, gas.gamma, flux_options) : roe_flux(wl, wp, n, 0.0, gas.gamma, flux_options);
        for (int r = 0; r < kFlowVariables; ++r)
          d[static_cast<std::size_t>(r * kFlowVariables + k)] = (fp[static_cast<std::size_t>(r)] - f0[static_cast<std::size_t>(r)]) / h;
      }
      return d;
    };
    const FlowBlock al = derivative(true);
    add(S::owner, S::owner, al, area);
    if (f < ni) {
      const FlowBlock ar = derivative(false);
      add(S::owner, S::neighbour, ar, area);
      add(S::neighbour, S::owner, al, -area);
      add(S::neighbour, S::neighbour, ar, -area);
    }
  };
  BlockSparseMatrix a(mesh);
  for (auto _ : state) {
    a.set_zero();
    if (parallel) {
      assemble_faces_parallel(a, mesh, [&](Index f, FaceBlockList& list) {
        face_blocks(f, [&](S r, S c, const FlowBlock& b, double scale) { list.add(r, c, b, scale); });
      });
    } else {
      for (Index f = 0; f < mesh.num_faces(); ++f)
        face_blocks(f, [&](S r, S c, const FlowBlock& b, double scale) {
          const Index row = r == S::owner ? mesh.face_owner(f) : mesh.face_neighbour(f);
          const Index col = c == S::owner ? mesh.face_owner(f) : mesh.face_neighbour(f);
          a.add(row == col ? a.diagonal(row) : a.find(row, col), b, scale);
        });
    }
    benchmark::DoNotOptimize(a.block(0).data());
  }
  state.counters["cells"] = mesh.num_cells();
  state.counters["time_per_cell"] = benchmark::Counter(
      static_cast<double>(mesh.num_cells()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_FaceJacobianAssembly)->Args({1, 0})->Args({1, 1})->Args({2, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PartitionedIlu)->Args({1, 1})->Args({2, 1})->Args({1, 2})->Args({2, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PartitionedGmres, block24_tol1e-2, std::string("block24"), 1e-2)
    ->ArgsProduct({{1, 2}, {100, 10000}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_PartitionedGmres, block24_tol1e-6, std::string("block24"), 1e-6)
    ->ArgsProduct({{1, 2}, {100, 10000}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_PartitionedGmres, flat_plate_tol1e-2, std::string("flat_plate"), 1e-2)
    ->ArgsProduct({{1, 2}, {100, 10000}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK_CAPTURE(BM_PartitionedGmres, flat_plate_tol1e-6, std::string("flat_plate"), 1e-6)
    ->ArgsProduct({{1, 2}, {100, 10000}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
// ==== end of the partitioned ILU(0) cases ====

BENCHMARK_MAIN();
