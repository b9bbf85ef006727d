#include "wingrock/solve_command.hpp"

#include "wingrock/interrupt_guard.hpp"
#include "wingrock/progress.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "wingrock/cli.hpp"
#include "wingrock/fullorder/checkpoint.hpp"
#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/fullorder/forces.hpp"
#include "wingrock/fullorder/solution_transfer.hpp"
#include "wingrock/fullorder/surface_data.hpp"
#include "wingrock/fullorder/turbulence_model.hpp"
#include "wingrock/model_setup.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/overset_cycle.hpp"
#include "wingrock/provenance.hpp"
#include "wingrock/solve_case.hpp"
#include "wingrock/unsteady_run.hpp"

namespace wingrock::cli {

namespace fo = wingrock::fullorder;
namespace fs = std::filesystem;
using nlohmann::json;

CLI::App* add_solve_command(CLI::App& app, SolveSettings& s) {
  CLI::App* cmd = app.add_subcommand(
      "solve", "Flow solution of a case file (docs/case-file.md): steady (residuals, forces, surface data, checkpoints) "
               "or, with [time], unsteady on moving / overset grids (per-step histories, campaign record, snapshots)");
  cmd->add_option("CASE", s.case_file, "case file (TOML)");
  cmd->add_option("--out", s.out, "output folder (overrides output.directory of the case)");
  cmd->add_option("--json", s.json, "also write the summary (summary.json of the output folder) to this file");
  cmd->add_flag("--resume", s.resume, "continue from checkpoint.h5 in the output folder (same case and mesh)");
  cmd->add_flag("--list-options", s.list_options, "print the case-file reference (docs/case-file.md) and exit");
  cmd->add_option("--assembly-only", s.assembly_only,
                  "overset case: assemble the overset grids at N positions over one cycle of the motion without solving "
                  "the flow; prints receptors / holes / orphans per position (exit 1 when any position has orphans)");
  return cmd;
}

namespace {

struct HistoryRow {
  int iteration = 0;
  double residual = 0, drop = 0, cfl = 0;
  int linear = 0;
  bool rejected = false;
  double turbulence_residual = 0, turbulence_drop = 0;
  std::string reason;
};

constexpr const char* kHistoryHeader = "iteration,residual,drop_orders,cfl,linear_iterations,rejected,turbulence_residual,turbulence_drop_orders,reason";

std::string number17(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string commented(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out += "# " + line + "\n";
  return out;
}

std::string history_csv(const std::vector<HistoryRow>& rows, const std::string& resolved) {
  std::string out = commented("wingrock solve residual history; residual: L2 norm of all equations, each over its "
                              "free-stream flux, m^2; the resolved case follows\n" + resolved);
  out += kHistoryHeader;
  out += "\n";
  for (const auto& r : rows) {
    std::string reason = r.reason;
    for (char& ch : reason)
      if (ch == ',' || ch == '\n' || ch == '"') ch = ';';
    out += std::to_string(r.iteration) + "," + number17(r.residual) + "," + number17(r.drop) + "," + number17(r.cfl) + "," +
           std::to_string(r.linear) + "," + (r.rejected ? "1" : "0") + "," + number17(r.turbulence_residual) + "," +
           number17(r.turbulence_drop) + "," + reason + "\n";
  }
  return out;
}

// The rows of an earlier history.csv up to `last_iteration` (a resumed run continues it).
std::vector<HistoryRow> read_history(const fs::path& path, int last_iteration) {
  std::vector<HistoryRow> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("iteration,", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    if (cells.size() < 8) continue;
    HistoryRow r;
    try {
      r.iteration = std::stoi(cells[0]);
      r.residual = std::stod(cells[1]);
      r.drop = std::stod(cells[2]);
      r.cfl = std::stod(cells[3]);
      r.linear = std::stoi(cells[4]);
      r.rejected = cells[5] == "1";
      r.turbulence_residual = std::stod(cells[6]);
      r.turbulence_drop = std::stod(cells[7]);
      r.reason = cells.size() > 8 ? cells[8] : "";
    } catch (const std::logic_error&) {
      continue;
    }
    if (r.iteration <= last_iteration) rows.push_back(r);
  }
  return rows;
}

// Keys that may change between a run and its resumption (more iterations, another output folder or
// output choices); every other option must be equal.
bool may_differ_on_resume(const std::string& key) {
  return key == "solver.max_iterations" || key == "solver.residual_drop_orders" || key == "time.steps" ||
         key.rfind("output.", 0) == 0;
}

}  // namespace

// Empty when the checkpoint's case is this case (up to may_differ_on_resume), else the first difference.
std::string case_difference(const SolveCase& c, const std::string& checkpoint_case) {
  ResolvedOptions old;
  try {  // through the same mapping, so options that do not apply are dropped the same way
    old = load_solve_case_text(checkpoint_case, "checkpoint case", c.directory).options;
  } catch (const UsageError& e) {
    return std::string("its stored case does not load: ") + e.what();
  }
  auto text = [](const OptionValue& v) {
    if (const auto* d = std::get_if<double>(&v)) return format_number(*d);
    if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
    if (const auto* s = std::get_if<std::string>(&v)) return "\"" + *s + "\"";
    if (const auto* b = std::get_if<bool>(&v)) return std::string(*b ? "true" : "false");
    if (const auto* a = std::get_if<std::vector<double>>(&v)) {
      std::string out = "[";
      for (std::size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + format_number((*a)[k]);
      return out + "]";
    }
    return std::string("(not set)");
  };
  for (const auto& [key, entry] : c.options.entries()) {
    if (may_differ_on_resume(key)) continue;
    const auto it = old.entries().find(key);
    if (it != old.entries().end() && it->second.value == entry.value) continue;
    const std::string here = text(entry.value);
    const std::string there = it == old.entries().end() ? std::string("(not set)") : text(it->second.value);
    return "key '" + key + "' is " + there + " there, " + here + " here";
  }
  for (const auto& [key, entry] : old.entries())
    if (!may_differ_on_resume(key) && !c.options.has(key)) return "key '" + key + "' is set there, not here";
  return {};
}

namespace {

}  // namespace

namespace {

// Grid sequencing (solver.sequencing_levels): the case on its generator's coarser levels, coarsest first,
// each for sequencing_iterations and started from the one before (a first-order start, if asked, on the
// coarsest only), then `u` (and the turbulence state) of `mesh` from the last. Returns one JSON entry per
// level. Throws UsageError when interrupted (nothing of a sequencing stage is saved).
json run_grid_sequencing(const SolveCase& c, const fo::Mesh& mesh, std::vector<fo::FlowVector>& u,
                         fo::TurbulenceModel* turbulence, const std::function<void(const std::string&)>& say) {
  json sequencing = json::array();
  std::unique_ptr<fo::Mesh> previous_mesh;
  std::vector<fo::FlowVector> previous_u;
  std::vector<double> previous_turbulence;
  auto transfer_to = [&](const fo::Mesh& target, std::vector<fo::FlowVector>& state_u, fo::TurbulenceModel* model) {
    const fo::CellTransfer transfer = fo::locate_donor_cells(*previous_mesh, target);
    state_u = fo::transfer_cells<fo::FlowVector>(transfer, previous_u);
    if (model) {
      const std::size_t nv = model->variable_names().size();
      std::vector<double> per_cell(nv * static_cast<std::size_t>(target.num_cells()));
      for (std::size_t t = 0; t < transfer.donor.size(); ++t)
        for (std::size_t k = 0; k < nv; ++k)
          per_cell[t * nv + k] = previous_turbulence[static_cast<std::size_t>(transfer.donor[t]) * nv + k];
      std::copy(per_cell.begin(), per_cell.end(), model->state().begin());
    }
    return transfer.outside;
  };
  for (int level = c.sequencing_levels; level >= 1; --level) {
    const auto level_start = std::chrono::steady_clock::now();
    auto [name, level_mesh] = build_coarser_case_mesh(c, level);
    std::vector<fo::FlowVector> lu(static_cast<std::size_t>(level_mesh.num_cells()),
                                   fo::conservative_from_primitive(c.free_stream.primitive, c.gas.gamma));
    fo::PseudoTimeState level_state;
    int outside = 0;
    int iterations = 0;
    double level_drop = 0.0;
    auto run_stage = [&](int order, int until) {
      fo::SpatialOptions spatial = c.spatial;
      spatial.order = order;
      fo::FlowResidual flow(level_mesh, c.gas, c.free_stream.primitive, c.boundaries, spatial);
      std::unique_ptr<fo::TurbulenceModel> model =
          c.turbulent ? fo::make_turbulence_model(c.turbulence_model, flow, c.turbulence) : nullptr;
      if (previous_mesh && iterations == 0) outside = static_cast<int>(transfer_to(level_mesh, lu, model.get()));
      else if (model && !previous_turbulence.empty() && iterations > 0)
        std::copy(previous_turbulence.begin(), previous_turbulence.end(), model->state().begin());
      fo::PseudoTimeOptions options = c.solver;
      options.max_iterations = until;
      if (order < c.spatial.order) options.residual_drop_orders = 1e9;  // the first-order stage runs its iterations
      fo::PseudoTimeSolver solver(flow, options);
      if (model) solver.set_turbulence(model.get());
      const fo::PseudoTimeResult r = solver.solve(lu, [&](const fo::IterationReport&) { return !InterruptGuard::requested(); },
                                                  level_state);
      level_state = r.state;
      if (order < c.spatial.order) level_state.cfl = 0.0;  // the second-order stage starts from cfl_start
      iterations = r.iterations;
      level_drop = r.drop_orders;
      previous_turbulence = model ? std::vector<double>(model->state().begin(), model->state().end()) : std::vector<double>{};
    };
    {
      InterruptGuard guard;
      const bool coarsest = level == c.sequencing_levels;
      const int first = coarsest && c.spatial.order > 1 ? std::min(c.first_order_iterations, c.sequencing_iterations) : 0;
      if (first > 0) run_stage(1, first);
      if (!InterruptGuard::requested()) run_stage(c.spatial.order, c.sequencing_iterations);
    }
    if (InterruptGuard::requested())
      throw UsageError("solve interrupted during grid sequencing on level " + name + " (nothing saved; rerun)");
    const double seconds = seconds_since(level_start);
    char line[200];
    std::snprintf(line, sizeof line, "sequencing: level %s (%d cells): %d iterations, residual dropped %.2f orders, %.1f s",
                  name.c_str(), static_cast<int>(level_mesh.num_cells()), iterations, level_drop, seconds);
    say(line);
    sequencing.push_back({{"level", name}, {"cells", level_mesh.num_cells()}, {"iterations", iterations},
                          {"residual_drop_orders", level_drop}, {"wall_s", seconds}, {"cells_outside_previous", outside}});
    previous_mesh = std::make_unique<fo::Mesh>(std::move(level_mesh));
    previous_u = std::move(lu);
  }
  const int outside = static_cast<int>(transfer_to(mesh, u, turbulence));
  if (outside > 0) say(std::to_string(outside) + " cells of this mesh lie outside the coarser level (nearest cell used)");
  return sequencing;
}

}  // namespace

int run_solve(const SolveSettings& s, const CommandContext& context) {
  if (s.list_options) {
    context.out << case_file_reference();
    return kExitSuccess;
  }
  if (s.case_file.empty()) throw UsageError("solve: the case file CASE is required (or --list-options)");
  const auto t0 = std::chrono::steady_clock::now();
  SolveCase c = load_solve_case(s.case_file);
  if (s.assembly_only > 0) {
    AssemblyCycleOptions options;
    options.positions = s.assembly_only;
    const AssemblyCycle cycle = assembly_cycle(c, options);
    context.out << format_assembly_cycle(cycle);
    if (!s.json.empty()) {
      check_output_file(s.json, "--json");
      std::ofstream(s.json) << assembly_cycle_json(cycle).dump(2) << "\n";
    }
    return cycle.max_orphans() == 0 ? kExitSuccess : kExitFailure;
  }
  if (!s.out.empty()) {
    c.output_directory = s.out;
    c.options.set("output.directory", s.out, false);
  }
  check_output_folder(c.output_directory, s.out.empty() ? "output.directory" : "--out");
  if (!s.json.empty()) check_output_file(s.json, "--json");
  if (c.unsteady.enabled) return run_unsteady_solve(s, context, c, t0);
  const fs::path dir = c.output_directory;
  const fs::path checkpoint_path = dir / "checkpoint.h5";
  if (s.resume && !fs::exists(checkpoint_path))
    throw UsageError("--resume: no checkpoint '" + checkpoint_path.string() + "' (run without --resume first)");

  auto say = [&](const std::string& text) {
    if (!context.quiet) context.err << "solve: " << text << "\n" << std::flush;
  };
  say("building the " + c.generator + " mesh");
  const fo::Mesh mesh = build_case_mesh(c);
  resolve_boundaries(c, mesh);
  const std::string resolved = c.resolved_toml();
  const std::string fingerprint = fo::mesh_fingerprint(mesh);
  say(std::to_string(mesh.num_cells()) + " cells; free stream M = " + format_number(c.free_stream.mach) + ", V = " +
      format_number(c.free_stream.speed) + " m/s, rho = " + format_number(c.free_stream.density) + " kg/m^3, p = " +
      format_number(c.free_stream.pressure) + " Pa");

  // Stages: first order for numerics.first_order_iterations (a robust start from the uniform stream), then
  // the case's order. Which stage runs depends on the iteration count only, so a resumed run picks the same.
  struct Stage {
    std::unique_ptr<fo::FlowResidual> flow;
    std::unique_ptr<fo::TurbulenceModel> turbulence;
  };
  auto make_stage = [&](int order) {
    Stage stage;
    fo::SpatialOptions spatial = c.spatial;
    spatial.order = order;
    stage.flow = std::make_unique<fo::FlowResidual>(mesh, c.gas, c.free_stream.primitive, c.boundaries, spatial);
    if (c.turbulent) stage.turbulence = fo::make_turbulence_model(c.turbulence_model, *stage.flow, c.turbulence);
    return stage;
  };
  // With grid sequencing the first-order start belongs to the coarsest level (below), not to this one.
  const int first_order_end = c.spatial.order > 1 && c.sequencing_levels == 0 ? c.first_order_iterations : 0;
  Stage final_stage = make_stage(c.spatial.order);
  Stage start_stage = first_order_end > 0 ? make_stage(1) : Stage{};
  auto stage_at = [&](int iteration) -> Stage& { return iteration < first_order_end ? start_stage : final_stage; };
  Stage* current = &final_stage;

  std::vector<fo::FlowVector> u(static_cast<std::size_t>(mesh.num_cells()),
                                fo::conservative_from_primitive(c.free_stream.primitive, c.gas.gamma));
  fo::PseudoTimeState state;
  std::vector<HistoryRow> history;
  if (s.resume) {
    fo::Checkpoint checkpoint;
    try {
      checkpoint = fo::read_checkpoint(checkpoint_path, mesh);
    } catch (const fo::CheckpointError& e) {
      throw UsageError(std::string("--resume: ") + e.what());
    }
    if (const auto difference = case_difference(c, checkpoint.resolved_case); !difference.empty())
      throw UsageError("--resume: " + checkpoint_path.string() + " was written for another case (" + difference +
                       "); use another output folder or run without --resume");
    current = &stage_at(checkpoint.solver_state.iteration);
    fo::TurbulenceModel* turbulence = current->turbulence.get();
    const std::vector<std::string> names = turbulence ? turbulence->variable_names() : std::vector<std::string>{};
    if (checkpoint.extra_names != names)
      throw UsageError("--resume: " + checkpoint_path.string() + " holds other turbulence variables than this case");
    u = checkpoint.conservative;
    if (turbulence) std::copy(checkpoint.extra.begin(), checkpoint.extra.end(), turbulence->state().begin());
    state = checkpoint.solver_state;
    history = read_history(dir / "history.csv", state.iteration);
    say("resuming at iteration " + std::to_string(state.iteration) + " from " + checkpoint_path.string());
  }

  // Grid sequencing (fresh runs only: a resumed run continues from its own checkpoint).
  const json sequencing = !s.resume && c.sequencing_levels > 0
                              ? run_grid_sequencing(c, mesh, u, final_stage.turbulence.get(), say)
                              : json::array();

  fs::create_directories(dir);
  write_text_atomically(dir / "case.toml", "# wingrock solve: the resolved case (every option, defaults included)\n" + resolved);

  if (!s.resume) current = &stage_at(0);
  auto save_checkpoint = [&] {
    fo::TurbulenceModel* turbulence = current->turbulence.get();
    fo::Checkpoint checkpoint;
    checkpoint.conservative = u;
    if (turbulence) {
      checkpoint.extra_names = turbulence->variable_names();
      checkpoint.extra.assign(turbulence->state().begin(), turbulence->state().end());
    }
    checkpoint.solver_state = state;
    checkpoint.resolved_case = resolved;
    checkpoint.mesh_fingerprint = fingerprint;
    // History first: a kill between the two writes leaves the history ahead of the checkpoint (a resume
    // keeps its rows up to the checkpoint's iteration and recomputes the rest), never behind it.
    write_text_atomically(dir / "history.csv", history_csv(history, resolved));
    fo::write_checkpoint(checkpoint_path, checkpoint);
  };

  // Progress: every progress_interval iterations (and rejected updates), with the rate and an estimate of
  // the time left from the recent drop rate (capped by the iterations left).
  const int total = c.solver.max_iterations;
  const auto solve_start = std::chrono::steady_clock::now();
  const int first_iteration = state.iteration;
  const double first_drop = history.empty() ? 0.0 : history.back().drop;
  auto progress = [&](const fo::IterationReport& r) {
    if (InterruptGuard::requested()) return false;
    if (context.quiet) return true;
    const bool last = r.iteration >= total || r.drop_orders >= c.solver.residual_drop_orders;
    if (r.iteration % c.progress_interval != 0 && !r.rejected && !last) return true;
    const double elapsed = seconds_since(solve_start);
    const int done = r.iteration - first_iteration;
    const double rate = done > 0 && elapsed > 0 ? done / elapsed : 0.0;
    double left = rate > 0 ? (total - r.iteration) / rate : NAN;
    const double orders_per_s = elapsed > 0 ? (r.drop_orders - first_drop) / elapsed : 0.0;
    if (orders_per_s > 0) left = std::min(left, (c.solver.residual_drop_orders - r.drop_orders) / orders_per_s);
    char line[320];
    std::snprintf(line, sizeof line, "solve: it %d/%d  residual %.3e  drop %.2f/%g orders  CFL %.3g  %.2f it/s  left ~%s%s%s",
                  r.iteration, total, r.residual, r.drop_orders, c.solver.residual_drop_orders, r.cfl, rate,
                  format_duration(std::max(0.0, left)).c_str(), r.rejected ? "  rejected: " : "", r.rejected ? r.reason.c_str() : "");
    context.err << line;
    if (c.turbulent)
      context.err << "  (turbulence residual " << r.turbulence_residual << ", drop " << r.turbulence_drop_orders << ")";
    context.err << "\n" << std::flush;
    return true;
  };

  fo::PseudoTimeResult result;
  result.state = state;
  result.stop_reason = state.iteration >= total ? "max_iterations" : "";
  {
    InterruptGuard guard;
    while (state.iteration < total) {
      Stage& stage = stage_at(state.iteration);
      if (&stage != current) {  // first order done: continue at the case's order from cfl_start
        if (stage.turbulence)
          std::copy(current->turbulence->state().begin(), current->turbulence->state().end(), stage.turbulence->state().begin());
        current = &stage;
      }
      if (first_order_end > 0 && state.iteration == first_order_end) state.cfl = 0.0;
      fo::PseudoTimeOptions options = c.solver;
      if (c.checkpoint_interval > 0) options.max_iterations = std::min(total, state.iteration + c.checkpoint_interval);
      if (state.iteration < first_order_end) {
        options.max_iterations = std::min(options.max_iterations, first_order_end);
        options.residual_drop_orders = 1e9;  // the first-order stage always runs its iterations
      }
      fo::PseudoTimeSolver solver(*current->flow, options);
      if (current->turbulence) solver.set_turbulence(current->turbulence.get());
      const int before = state.iteration;
      result = solver.solve(u, progress, state);
      for (const auto& r : result.history)
        history.push_back({r.iteration, r.residual, r.drop_orders, r.cfl, r.linear_iterations, r.rejected,
                           r.turbulence_residual, r.turbulence_drop_orders, r.reason});
      state = result.state;
      save_checkpoint();
      if (result.stop_reason != "max_iterations" || state.iteration <= before) break;
    }
  }
  if (history.empty() || result.history.empty()) save_checkpoint();  // nothing ran: still leave a consistent folder
  const bool converged = result.converged || (!history.empty() && history.back().drop >= c.solver.residual_drop_orders &&
                                              result.stop_reason == "converged");
  const bool diverged = result.stop_reason.rfind("diverged", 0) == 0;
  const bool interrupted = InterruptGuard::requested() || result.stop_reason == "stopped by caller";
  const double drop = history.empty() ? 0.0 : [&] {
    for (auto it = history.rbegin(); it != history.rend(); ++it)
      if (!it->rejected) return it->drop;
    return history.back().drop;
  }();

  // Loads and surface data at the final (last good) state.
  fo::FlowResidual& residual = *current->flow;
  fo::TurbulenceModel* turbulence = current->turbulence.get();
  std::vector<fo::FlowVector> r(u.size());
  residual.evaluate(u, r);
  const std::vector<std::size_t> walls = wall_patches(c);
  const std::span<const double> eddy = turbulence ? turbulence->eddy_viscosity() : std::span<const double>{};
  const fo::ForceReport forces = fo::integrate_forces(residual, walls, c.reference, eddy);
  const std::vector<fo::SurfaceRow> rows = fo::surface_data(residual, walls, c.reference, eddy);

  json outputs;
  outputs["case"] = (dir / "case.toml").string();
  outputs["history_csv"] = (dir / "history.csv").string();
  outputs["checkpoint"] = checkpoint_path.string();
  if (c.write_surface_csv) {
    fo::write_surface_csv(dir / "surface.csv", rows, resolved);
    outputs["surface_csv"] = (dir / "surface.csv").string();
  }
  if (c.write_cgns) {
    std::vector<fo::CellField> fields = fo::flow_cell_fields(residual.primitive(), c.gas.gamma, c.gas.gas_constant);
    if (turbulence) {
      const auto names = turbulence->variable_names();
      const auto values = turbulence->state();
      const std::size_t nv = names.size();
      for (std::size_t k = 0; k < nv; ++k) {
        fo::CellField f{names[k] == "nu_tilde" ? "TurbulentSANuTilde" : names[k], {}};
        for (std::size_t cell = 0; cell < u.size(); ++cell) f.values.push_back(values[cell * nv + k]);
        fields.push_back(std::move(f));
      }
      fields.push_back({"ViscosityEddy", std::vector<double>(eddy.begin(), eddy.end())});
    }
    fo::write_cgns_solution(dir / "solution.cgns", mesh, fields, walls, fo::surface_fields(rows), resolved);
    outputs["cgns"] = (dir / "solution.cgns").string();
  }
  outputs["summary"] = (dir / "summary.json").string();

  json summary;
  summary["cells"] = mesh.num_cells();
  summary["iterations"] = state.iteration;
  summary["residual_drop_orders"] = drop;
  summary["wall_s"] = seconds_since(t0);
  summary["coefficients"] = {{"CL", forces.CL}, {"CD", forces.CD}, {"CY", forces.CY},
                             {"Cl", forces.Cl}, {"Cm", forces.Cm}, {"Cn", forces.Cn}};
  summary["surface_csv"] = c.write_surface_csv ? json((dir / "surface.csv").string()) : json(nullptr);
  summary["converged"] = converged;
  summary["sequencing"] = sequencing;  // per coarser level (solver.sequencing_levels), coarsest first
  summary["stop_reason"] = interrupted ? std::string("interrupted") : result.stop_reason;
  if (c.turbulent) summary["turbulence_residual_drop_orders"] = history.empty() ? 0.0 : history.back().turbulence_drop;
  summary["forces_N"] = {{"mesh_axes", {forces.force[0], forces.force[1], forces.force[2]}},
                         {"lift", forces.lift}, {"drag", forces.drag}, {"side_force", forces.side_force}};
  summary["moments_Nm"] = {{"mesh_axes", {forces.moment[0], forces.moment[1], forces.moment[2]}}};
  summary["dynamic_pressure_Pa"] = forces.q;
  summary["free_stream"] = {{"mach", c.free_stream.mach}, {"speed_m_s", c.free_stream.speed},
                            {"density_kg_m3", c.free_stream.density}, {"pressure_Pa", c.free_stream.pressure},
                            {"temperature_K", c.free_stream.temperature}, {"viscosity_Pa_s", c.free_stream.viscosity},
                            {"reynolds", c.free_stream.reynolds}};
  summary["outputs"] = outputs;
  summary["resumed_from_iteration"] = s.resume ? json(first_iteration) : json(nullptr);
  summary["case_file"] = s.case_file;
  summary["case"] = resolved;
  summary["command"] = "solve";
  summary["command_line"] = context.command_line;
  summary["wingrock_version"] = WINGROCK_VERSION;
  const std::string text = dump_json(summary);
  write_text_atomically(dir / "summary.json", text);
  if (!s.json.empty()) write_text_atomically(s.json, text);

  char line[256];
  std::snprintf(line, sizeof line, "solve: %d cells, %d iterations, residual dropped %.2f orders (%s), %.1f s\n",
                mesh.num_cells(), state.iteration, drop, converged ? "converged" : result.stop_reason.c_str(),
                seconds_since(t0));
  context.out << line;
  std::snprintf(line, sizeof line, "  CL %.6g  CD %.6g  CY %.6g  Cl %.6g  Cm %.6g  Cn %.6g\n", forces.CL, forces.CD, forces.CY,
                forces.Cl, forces.Cm, forces.Cn);
  context.out << line << "wrote " << dir.string() << "/ (case.toml, history.csv, checkpoint.h5"
              << (c.write_surface_csv ? ", surface.csv" : "") << (c.write_cgns ? ", solution.cgns" : "") << ", summary.json)\n";

  if (interrupted) {
    context.err << "wingrock: error: solve interrupted at iteration " << state.iteration << "; state saved in "
                << checkpoint_path.string() << " (continue with --resume)\n";
    return kExitFailure;
  }
  if (diverged) {
    context.err << "wingrock: error: solve stopped at iteration " << state.iteration << ": " << result.stop_reason
                << "; outputs written from it: " << checkpoint_path.string() << " and " << dir.string()
                << "/ (lower solver.cfl_start or solver.cfl_growth, or use numerics.order = 1 to start)\n";
    return kExitFailure;
  }
  if (!converged)
    context.err << "wingrock: warning: not converged after " << state.iteration << " iterations (residual dropped "
                << format_number(drop) << " of " << format_number(c.solver.residual_drop_orders)
                << " orders); continue with a larger solver.max_iterations and --resume\n";
  return kExitSuccess;
}

}  // namespace wingrock::cli
