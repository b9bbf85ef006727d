// Cost of the overset assembly on the coarse delta80 composite (sharp-edged near-body grid, small outer
// extent 0.4/0.8/0.45/0.45 root chords, ~1.0e5 cells, inside a Cartesian background of 0.05 m cells,
// ~1.4e5 cells): one assemble() at a fixed placement; one re-assembly after a rigid roll of the wing
// (place_component, which recomputes the composite's geometry, then assemble(), as every physical time
// step does); the receptor interpolation of the flow state (every inner iteration). 1 and 2 OpenMP
// threads. Counters: cells, cells_per_second (composite cells / time), receptors.
//   build/bin/overset_benchmark [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "wingrock/fullorder/background_mesh.hpp"
#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/overset_assembly.hpp"

namespace {

using namespace wingrock::fullorder;

struct Case {
  std::unique_ptr<CompositeMesh> composite;
  std::vector<PatchBoundary> boundaries;
};

Case& delta80_case() {
  static Case c = [] {
    DeltaWingSpec spec = delta80_spec("sharp");
    spec.extent = {0.4, 0.8, 0.45, 0.45};
    BackgroundMeshSpec bg;
    bg.lower = {-1.5, -1.5, -1.5};
    bg.upper = {3.5, 1.5, 1.5};
    bg.box_lower = {-0.7, -0.8, -0.825};
    bg.box_upper = {2.2, 0.8, 0.775};
    bg.box_spacing = 0.05;
    bg.stretching = 1.3;
    std::vector<ComponentMesh> parts;
    parts.push_back({"background", background_mesh(bg)});
    parts.push_back({"wing", delta_wing_mesh(spec)});
    Case out;
    out.composite = std::make_unique<CompositeMesh>(std::move(parts));
    out.boundaries = {{"background:farfield", BoundaryKind::farfield, {}},
                      {"wing:wing", BoundaryKind::slip_wall, {}},
                      {"wing:farfield", BoundaryKind::overset, {}}};
    return out;
  }();
  return c;
}

RigidTransform roll(double degrees) {
  return RigidTransform::rotation_about_axis({0, 0, 0}, {1, 0, 0}, degrees * std::numbers::pi / 180.0);
}

void BM_Assemble(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Case& c = delta80_case();
  c.composite->place_component(1, roll(5.0));
  OversetAssembly assembly(*c.composite, c.boundaries);
  for (auto _ : state) {
    assembly.assemble();
    benchmark::DoNotOptimize(assembly.roles().data());
  }
  const double cells = c.composite->mesh().num_cells();
  state.counters["cells"] = cells;
  state.counters["receptors"] = assembly.statistics().receptor_cells;
  state.counters["orphans"] = assembly.statistics().orphan_cells;
  state.counters["cells_per_second"] = benchmark::Counter(cells, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_MoveAndAssemble(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Case& c = delta80_case();
  OversetAssembly assembly(*c.composite, c.boundaries);
  int step = 0;
  for (auto _ : state) {
    c.composite->place_component(1, roll(5.0 * std::sin(0.1 * ++step)));
    assembly.assemble();
    benchmark::DoNotOptimize(assembly.roles().data());
  }
  const double cells = c.composite->mesh().num_cells();
  state.counters["cells"] = cells;
  state.counters["cells_per_second"] = benchmark::Counter(cells, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Interpolate(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Case& c = delta80_case();
  c.composite->place_component(1, roll(5.0));
  OversetAssembly assembly(*c.composite, c.boundaries);
  assembly.assemble();
  const Gas gas;
  std::vector<FlowVector> u(static_cast<std::size_t>(c.composite->mesh().num_cells()),
                            conservative_from_primitive({1.225, 25.0, 0.0, 5.0, 101325.0}, gas.gamma));
  for (auto _ : state) {
    assembly.interpolate(u);
    benchmark::DoNotOptimize(u.data());
  }
  state.counters["receptors"] = assembly.statistics().receptor_cells;
}

}  // namespace

BENCHMARK(BM_Assemble)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MoveAndAssemble)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Interpolate)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_MAIN();
