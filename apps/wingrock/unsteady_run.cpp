#include "wingrock/unsteady_run.hpp"

#include "wingrock/interrupt_guard.hpp"
#include "wingrock/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "wingrock/cli.hpp"
#include "wingrock/datasets/campaign.hpp"
#include "wingrock/fullorder/checkpoint.hpp"
#include "wingrock/fullorder/composite_mesh.hpp"
#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/fullorder/unsteady_simulation.hpp"
#include "wingrock/model_setup.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/provenance.hpp"
#include "wingrock/unsteady_case.hpp"

namespace wingrock::cli {

namespace fo = wingrock::fullorder;
namespace ds = wingrock::datasets;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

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

constexpr const char* kHeader =
    "step,t,phi,p,Cl,CL,CD,CY,Cm,Cn,roll_moment,inner_iterations,inner_drop_orders,inner_converged,coupling_iterations,"
    "coupling_change,receptor_cells,hole_cells,orphan_cells,assembly_s,step_s,conservation_error,max_gcl_defect";

std::string history_csv(const std::vector<fo::StepRecord>& rows, const std::string& resolved) {
  std::string out = commented(
      "wingrock solve (unsteady) step history: t s, phi rad, p rad/s, coefficients (Cl, Cm, Cn body axes of the "
      "recorded node; CL, CD, CY wind axes), roll_moment N m about the recorded node's axis, assembly_s and step_s "
      "wall seconds, conservation_error the overset mass error; the resolved case follows\n" + resolved);
  out += kHeader;
  out += "\n";
  for (const auto& r : rows) {
    out += std::to_string(r.step) + "," + number17(r.time) + "," + number17(r.phi) + "," + number17(r.p) + "," +
           number17(r.Cl) + "," + number17(r.CL) + "," + number17(r.CD) + "," + number17(r.CY) + "," + number17(r.Cm) +
           "," + number17(r.Cn) + "," + number17(r.roll_moment) + "," + std::to_string(r.inner_iterations) + "," +
           number17(r.inner_drop_orders) + "," + (r.inner_converged ? "1" : "0") + "," +
           std::to_string(r.coupling_iterations) + "," + number17(r.coupling_change) + "," +
           std::to_string(r.receptor_cells) + "," + std::to_string(r.hole_cells) + "," + std::to_string(r.orphan_cells) +
           "," + number17(r.assembly_seconds) + "," + number17(r.step_seconds) + "," + number17(r.conservation_error) +
           "," + number17(r.max_gcl_defect) + "\n";
  }
  return out;
}

// The rows of an earlier history.csv up to `last_step` (a resumed run continues it).
std::vector<fo::StepRecord> read_history(const fs::path& path, int last_step) {
  std::vector<fo::StepRecord> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("step,", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    if (cells.size() < 23) continue;
    fo::StepRecord r;
    try {
      std::size_t k = 0;
      r.step = std::stoi(cells[k++]);
      for (double* d : {&r.time, &r.phi, &r.p, &r.Cl, &r.CL, &r.CD, &r.CY, &r.Cm, &r.Cn, &r.roll_moment})
        *d = std::stod(cells[k++]);
      r.inner_iterations = std::stoi(cells[k++]);
      r.inner_drop_orders = std::stod(cells[k++]);
      r.inner_converged = cells[k++] == "1";
      r.coupling_iterations = std::stoi(cells[k++]);
      r.coupling_change = std::stod(cells[k++]);
      r.receptor_cells = std::stoi(cells[k++]);
      r.hole_cells = std::stoi(cells[k++]);
      r.orphan_cells = std::stoi(cells[k++]);
      r.assembly_seconds = std::stod(cells[k++]);
      r.step_seconds = std::stod(cells[k++]);
      r.conservation_error = std::stod(cells[k++]);
      r.max_gcl_defect = std::stod(cells[k++]);
    } catch (const std::logic_error&) {
      continue;
    }
    if (r.step <= last_step) rows.push_back(r);
  }
  return rows;
}

// The campaign record of the run so far.
ds::Record campaign_record(const SolveCase& c, const fo::UnsteadySimulation& sim, const std::vector<fo::StepRecord>& rows,
                           const std::string& resolved) {
  ds::Record r;
  r.name = c.unsteady.record_name;
  r.kind = *ds::parse_record_kind(c.unsteady.record_kind);
  ds::RecordConditions& k = r.conditions;
  k.alpha = c.free_stream.alpha;
  k.speed = c.free_stream.speed;
  k.density = c.free_stream.density;
  k.mach = c.free_stream.mach;
  k.reynolds = c.free_stream.reynolds > 0 ? c.free_stream.reynolds : ds::kUnknown;
  k.span = c.reference.span;
  k.area = c.reference.area;
  k.chord = c.reference.chord;
  if (sim.record_node() >= 0) {
    const auto node = static_cast<std::size_t>(sim.record_node());
    const fo::MotionNodeSpec& spec = sim.motion().spec(node);
    if (spec.law.kind == fo::MotionLawKind::free_roll) {
      k.inertia = spec.law.free_roll.inertia;
      const double half = 0.5 * k.span;
      k.inertia_nondim = k.inertia / (k.density * k.area * half * half * half);
    }
    if (r.kind == ds::RecordKind::forced)
      r.forced = ds::ForcedMotion{spec.law.a0, std::abs(spec.law.sin_coefficients.at(0)), spec.law.frequency};
  }
  auto column = [&](const std::string& name, const std::string& unit, auto get) {
    ds::Column col{name, {}, unit};
    for (const auto& row : rows) col.values.push_back(get(row));
    r.columns.push_back(std::move(col));
  };
  if (r.kind == ds::RecordKind::rotary) column("omega", "rad/s", [](const fo::StepRecord& s) { return s.p; });
  column("t", "s", [](const fo::StepRecord& s) { return s.time; });
  column("phi", "rad", [](const fo::StepRecord& s) { return s.phi; });
  column("p", "rad/s", [](const fo::StepRecord& s) { return s.p; });
  column("Cl", "1", [](const fo::StepRecord& s) { return s.Cl; });
  column("CL", "1", [](const fo::StepRecord& s) { return s.CL; });
  column("CD", "1", [](const fo::StepRecord& s) { return s.CD; });
  column("CY", "1", [](const fo::StepRecord& s) { return s.CY; });
  column("Cm", "1", [](const fo::StepRecord& s) { return s.Cm; });
  column("Cn", "1", [](const fo::StepRecord& s) { return s.Cn; });
  r.provenance.source = "fullorder";
  r.provenance.solver_version = std::string("wingrock ") + WINGROCK_VERSION;
  r.provenance.case_toml = resolved;
  double seconds = 0.0;
  for (const auto& row : rows) seconds += row.step_seconds;
  r.provenance.compute_seconds = seconds;
  return r;
}

void write_campaign_record(const fs::path& path, const ds::Record& record) {
  ds::Campaign campaign;
  std::error_code error;
  if (fs::exists(path, error)) {
    campaign = ds::read_campaign(path);
    campaign.records.erase(std::remove_if(campaign.records.begin(), campaign.records.end(),
                                          [&](const ds::Record& r) { return r.name == record.name; }),
                           campaign.records.end());
  } else {
    campaign.description = "full-order CFD runs of wingrock solve";
    campaign.source = "fullorder";
  }
  campaign.created_by = std::string("wingrock ") + WINGROCK_VERSION + " solve";
  campaign.records.push_back(record);
  ds::write_campaign(path, campaign);
}

// The composite mesh with plain patch names (letters, digits, '_'; safe in every CGNS reader): "wing:farfield"
// becomes "wing_farfield" (same cells in the same order, so cell fields apply unchanged).
fo::Mesh cgns_named_mesh(const fo::Mesh& mesh) {
  fo::MeshBuilder builder(std::vector<fo::Vec3>(mesh.nodes().begin(), mesh.nodes().end()));
  for (fo::Index c = 0; c < mesh.num_cells(); ++c) builder.add_cell(mesh.cell_type(c), mesh.cell_nodes(c));
  for (const auto& patch : mesh.patches()) {
    std::string name = patch.name;
    std::replace(name.begin(), name.end(), fo::component_patch_separator, '_');
    builder.declare_patch(name);
    for (fo::Index f = patch.first_face; f < patch.first_face + patch.num_faces; ++f)
      builder.add_boundary_face(mesh.face_nodes(f), name);
  }
  return std::move(builder).build();
}

}  // namespace

int run_unsteady_solve(const SolveSettings& s, const CommandContext& context, SolveCase& c,
                       std::chrono::steady_clock::time_point t0) {
  const fs::path dir = c.output_directory;
  const fs::path checkpoint_path = dir / "checkpoint.h5";
  const fs::path history_path = dir / "history.csv";
  const fs::path campaign_path = c.unsteady.campaign_path.is_absolute() ? c.unsteady.campaign_path : dir / c.unsteady.campaign_path;
  if (s.resume && !fs::exists(checkpoint_path))
    throw UsageError("--resume: no checkpoint '" + checkpoint_path.string() + "' (run without --resume first)");
  auto say = [&](const std::string& text) {
    if (!context.quiet) context.err << "solve: " << text << "\n" << std::flush;
  };
  say("building the unsteady case (" + std::to_string(std::max<std::size_t>(1, c.unsteady.components.size())) +
      " component grid" + (c.unsteady.overset() ? "s, overset" : "") + ")");
  std::unique_ptr<fo::UnsteadySimulation> sim = build_unsteady_simulation(c);
  const std::string resolved = c.resolved_toml();
  const std::string fingerprint = fo::mesh_fingerprint(sim->composite().reference_mesh());
  const double dt = c.unsteady.options.dual_time.time_step;
  say(std::to_string(sim->mesh().num_cells()) + " cells; M = " + format_number(c.free_stream.mach) + ", V = " +
      format_number(c.free_stream.speed) + " m/s; dt = " + format_number(dt) + " s, " +
      std::to_string(c.unsteady.options.steps) + " steps");

  std::vector<fo::StepRecord> history;
  int first_step = 0;
  if (s.resume) {
    fo::UnsteadyCheckpoint checkpoint;
    try {
      checkpoint = fo::read_unsteady_checkpoint(checkpoint_path);
    } catch (const fo::CheckpointError& e) {
      throw UsageError(std::string("--resume: ") + e.what());
    }
    if (checkpoint.mesh_fingerprint != fingerprint)
      throw UsageError("--resume: " + checkpoint_path.string() + " was written for another mesh (" +
                       checkpoint.mesh_fingerprint + ", this case: " + fingerprint + ")");
    if (const auto difference = case_difference(c, checkpoint.resolved_case); !difference.empty())
      throw UsageError("--resume: " + checkpoint_path.string() + " was written for another case (" + difference +
                       "); use another output folder or run without --resume");
    try {
      sim->restore(checkpoint.state);
    } catch (const std::invalid_argument& e) {
      throw UsageError("--resume: " + checkpoint_path.string() + ": " + e.what());
    }
    first_step = sim->steps_done();
    history = read_history(history_path, first_step);
    say("resuming at step " + std::to_string(first_step) + " (t = " + format_number(sim->time()) + " s) from " +
        checkpoint_path.string());
  } else if (!c.unsteady.initial_state.empty()) {
    // U^0 from another run on the same composite mesh (e.g. the body held at the start angle).
    const fs::path& from = c.unsteady.initial_state;
    fo::UnsteadyCheckpoint start;
    try {
      start = fo::read_unsteady_checkpoint(from);
    } catch (const fo::CheckpointError& e) {
      throw UsageError("time.initial_state: " + std::string(e.what()));
    }
    if (start.mesh_fingerprint != fingerprint)
      throw UsageError("time.initial_state: " + from.string() + " was written for another mesh (" + start.mesh_fingerprint +
                       ", this case: " + fingerprint + ")");
    fo::UnsteadySimulationState state = sim->state();
    if (start.state.u.size() != state.u.size() || start.state.turbulence.size() != state.turbulence.size())
      throw UsageError("time.initial_state: " + from.string() + " holds " + std::to_string(start.state.u.size()) +
                       " flow states and " + std::to_string(start.state.turbulence.size()) +
                       " turbulence values; this case needs " + std::to_string(state.u.size()) + " and " +
                       std::to_string(state.turbulence.size()) + " (another flow model?)");
    state.u = std::move(start.state.u);
    state.turbulence = std::move(start.state.turbulence);
    sim->restore(state);
    say("starting from the flow state of " + from.string() + " (step " + std::to_string(start.state.dual_time.step) +
        " of that run)");
  }


  fs::create_directories(dir);
  write_text_atomically(dir / "case.toml", "# wingrock solve: the resolved case (every option, defaults included)\n" + resolved);
  auto save = [&] {
    fo::UnsteadyCheckpoint checkpoint{sim->state(), resolved, fingerprint};
    // History first (a kill in between leaves it ahead of the checkpoint; a resume truncates it).
    write_text_atomically(history_path, history_csv(history, resolved));
    fo::write_unsteady_checkpoint(checkpoint_path, checkpoint);
    // A record needs a few rows (campaign.hpp validates it): written once it is complete enough.
    if (!history.empty())
      if (const ds::Record record = campaign_record(c, *sim, history, resolved); record.validate().empty())
        write_campaign_record(campaign_path, record);
  };
  std::vector<std::size_t> walls = sim->wall_patches();
  std::unique_ptr<fo::Mesh> cgns_mesh;  // built at the first snapshot, moved to the current nodes after
  auto snapshot = [&](const fs::path& path) {
    if (!cgns_mesh) cgns_mesh = std::make_unique<fo::Mesh>(cgns_named_mesh(sim->mesh()));
    else cgns_mesh->move_nodes(std::vector<fo::Vec3>(sim->mesh().nodes().begin(), sim->mesh().nodes().end()));
    fo::write_cgns_solution(path, *cgns_mesh, sim->snapshot_fields(), walls, {}, resolved);
  };

  const int total = c.unsteady.options.steps;
  const auto run_start = std::chrono::steady_clock::now();
  std::string stop_reason = sim->finished() ? "completed" : "";
  bool diverged = false, interrupted = false;
  {
    InterruptGuard guard;
    auto inner_progress = [&](const fo::IterationReport&) { return !InterruptGuard::requested(); };
    while (!sim->finished()) {
      if (InterruptGuard::requested()) {
        interrupted = true;
        break;
      }
      fo::StepRecord rec;
      const fo::UnsteadySimulationState before = sim->state();  // an interrupted step is not kept
      try {
        rec = sim->step(inner_progress);
      } catch (const std::runtime_error& e) {
        diverged = true;
        stop_reason = std::string("diverged: ") + e.what();
        break;
      }
      if (InterruptGuard::requested()) {  // the step's inner run was cut short: back to its start, so --resume redoes it
        interrupted = true;
        sim->restore(before);
        break;
      }
      history.push_back(rec);
      const int step = rec.step;
      if (!context.quiet && (step % c.unsteady.progress_interval == 0 || step == total || step == first_step + 1)) {
        const double elapsed = seconds_since(run_start);
        const double per_step = elapsed / std::max(1, step - first_step);
        char line[400];
        std::snprintf(line, sizeof line,
                      "solve: step %d/%d  t %.5g s  phi %.4f deg  Cl %.5g  inner %d its, drop %.2f%s  overset %d rec %d "
                      "holes %d orphans (assembly %.0f %%)  left ~%s",
                      step, total, rec.time, rec.phi * kRadToDeg, rec.Cl, rec.inner_iterations, rec.inner_drop_orders,
                      rec.coupling_iterations > 1 ? (" (" + std::to_string(rec.coupling_iterations) + " coupling solves)").c_str() : "",
                      rec.receptor_cells, rec.hole_cells, rec.orphan_cells,
                      rec.step_seconds > 0 ? 100.0 * rec.assembly_seconds / rec.step_seconds : 0.0,
                      format_duration(per_step * (total - step)).c_str());
        context.err << line << "\n" << std::flush;
      }
      if (c.unsteady.checkpoint_interval > 0 && step % c.unsteady.checkpoint_interval == 0) save();
      if (c.unsteady.snapshot_interval > 0 && step % c.unsteady.snapshot_interval == 0) {
        char name[40];
        std::snprintf(name, sizeof name, "step_%06d.cgns", step);
        fs::create_directories(dir / "snapshots");
        snapshot(dir / "snapshots" / name);
      }
    }
  }
  if (interrupted) {
    stop_reason = "interrupted";
  } else if (!diverged) {
    stop_reason = "completed";
  }
  save();
  if (c.write_cgns) snapshot(dir / "solution.cgns");

  // Summary.
  fo::Index orphans_max = 0, receptors = 0, holes = 0;
  double assembly = 0.0, step_time = 0.0, conservation_max = 0.0;
  for (const auto& r : history) {
    orphans_max = std::max(orphans_max, r.orphan_cells);
    conservation_max = std::max(conservation_max, std::abs(r.conservation_error));
    assembly += r.assembly_seconds;
    step_time += r.step_seconds;
  }
  if (!history.empty()) {
    receptors = history.back().receptor_cells;
    holes = history.back().hole_cells;
  }
  const fo::ForceReport forces = sim->forces();
  json outputs;
  outputs["case"] = (dir / "case.toml").string();
  outputs["history_csv"] = history_path.string();
  outputs["checkpoint"] = checkpoint_path.string();
  outputs["campaign"] = campaign_path.string();
  if (c.write_cgns) outputs["cgns"] = (dir / "solution.cgns").string();
  outputs["summary"] = (dir / "summary.json").string();
  json summary;
  summary["cells"] = sim->mesh().num_cells();
  summary["unsteady"] = true;
  summary["time_steps"] = sim->steps_done();
  summary["time_s"] = sim->time();
  summary["time_step_s"] = dt;
  summary["history"] = history_path.string();
  summary["overset"] = {{"orphans", orphans_max},
                        {"receptor_cells", receptors},
                        {"hole_cells", holes},
                        {"assembly_fraction_of_step", step_time > 0 ? assembly / step_time : 0.0},
                        {"max_abs_conservation_error", conservation_max}};
  summary["campaign_record"] = {{"file", campaign_path.string()}, {"name", c.unsteady.record_name}, {"kind", c.unsteady.record_kind}};
  summary["wall_s"] = seconds_since(t0);
  summary["wall_s_per_step"] = history.empty() ? 0.0 : step_time / static_cast<double>(history.size());
  summary["coefficients"] = {{"CL", forces.CL}, {"CD", forces.CD}, {"CY", forces.CY},
                             {"Cl", forces.Cl}, {"Cm", forces.Cm}, {"Cn", forces.Cn}};
  if (!history.empty()) summary["phi_rad"] = history.back().phi;
  summary["stop_reason"] = stop_reason;
  summary["free_stream"] = {{"mach", c.free_stream.mach}, {"speed_m_s", c.free_stream.speed},
                            {"density_kg_m3", c.free_stream.density}, {"pressure_Pa", c.free_stream.pressure},
                            {"temperature_K", c.free_stream.temperature}, {"reynolds", c.free_stream.reynolds}};
  summary["outputs"] = outputs;
  summary["resumed_from_step"] = s.resume ? json(first_step) : json(nullptr);
  summary["case_file"] = s.case_file;
  summary["case"] = resolved;
  summary["command"] = "solve";
  summary["command_line"] = context.command_line;
  summary["wingrock_version"] = WINGROCK_VERSION;
  const std::string text = dump_json(summary);
  write_text_atomically(dir / "summary.json", text);
  if (!s.json.empty()) write_text_atomically(s.json, text);

  char line[300];
  std::snprintf(line, sizeof line, "solve: %d cells, %d time steps to t = %.6g s (%s), %.1f s\n", sim->mesh().num_cells(),
                sim->steps_done(), sim->time(), stop_reason.c_str(), seconds_since(t0));
  context.out << line;
  std::snprintf(line, sizeof line, "  last step: phi %.6g deg  Cl %.6g  CL %.6g  CD %.6g  CY %.6g  Cm %.6g  Cn %.6g\n",
                history.empty() ? 0.0 : history.back().phi * kRadToDeg, forces.Cl, forces.CL, forces.CD, forces.CY,
                forces.Cm, forces.Cn);
  context.out << line << "wrote " << dir.string() << "/ (case.toml, history.csv, checkpoint.h5, "
              << campaign_path.filename().string() << (c.write_cgns ? ", solution.cgns" : "") << ", summary.json)\n";
  if (interrupted) {
    context.err << "wingrock: error: solve interrupted at step " << sim->steps_done() << "; state saved in "
                << checkpoint_path.string() << " (continue with --resume)\n";
    return kExitFailure;
  }
  if (diverged) {
    context.err << "wingrock: error: solve stopped at step " << sim->steps_done() + 1 << ": " << stop_reason
                << "; the last good state (step " << sim->steps_done() << ") is in " << checkpoint_path.string()
                << " (smaller time.time_step_s or time.inner_cfl_start)\n";
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace wingrock::cli
