#include "wingrock/overset_cycle.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "wingrock/command_context.hpp"
#include "wingrock/fullorder/composite_mesh.hpp"
#include "wingrock/fullorder/motion_tree.hpp"
#include "wingrock/solve_case.hpp"
#include "wingrock/unsteady_case.hpp"

namespace wingrock::cli {

namespace fo = wingrock::fullorder;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The node's angle at position k of n (see the header for the cycle of each law).
double cycle_angle(const fo::MotionTree& tree, std::size_t node, int k, int n, double run_duration,
                   const AssemblyCycleOptions& options) {
  const fo::MotionLaw& law = tree.spec(node).law;
  const double periodic = static_cast<double>(k) / n, sweep = static_cast<double>(k) / (n - 1);
  switch (law.kind) {
    case fo::MotionLawKind::fixed: return law.theta0;
    case fo::MotionLawKind::fourier: return tree.angle(node, periodic / law.frequency).theta;
    case fo::MotionLawKind::constant_rate:
      if (law.rate == 0.0) return law.theta0;
      return tree.angle(node, periodic * 2.0 * kPi / std::abs(law.rate)).theta;
    case fo::MotionLawKind::ramp: {
      const double duration = law.rate == 0.0 ? 0.0 : std::abs((law.theta_end - law.theta0) / law.rate);
      return tree.angle(node, sweep * duration).theta;
    }
    case fo::MotionLawKind::polynomial: {
      const double duration = std::isfinite(law.hold_after) ? law.hold_after : run_duration;
      return tree.angle(node, sweep * duration).theta;
    }
    case fo::MotionLawKind::free_roll: {
      const fo::FreeRollOptions& f = law.free_roll;
      double mid = 0.0, half = std::max(options.free_roll_amplitude, std::abs(law.theta0));
      if (std::isfinite(f.angle_min) && std::isfinite(f.angle_max)) {
        mid = 0.5 * (f.angle_min + f.angle_max);
        half = 0.5 * (f.angle_max - f.angle_min);
      }
      return mid + half * std::sin(2.0 * kPi * periodic);
    }
  }
  return law.theta0;
}

}  // namespace

std::string AssemblyCycleOptions::validate() const {
  if (positions < 2) return "positions: expected >= 2, got " + std::to_string(positions);
  if (!(free_roll_amplitude > 0.0)) return "free_roll_amplitude: expected > 0 rad, got " + std::to_string(free_roll_amplitude);
  return {};
}

fo::Index AssemblyCycle::max_orphans() const {
  fo::Index m = 0;
  for (const auto& p : positions) m = std::max(m, p.statistics.orphan_cells);
  return m;
}

fo::Index AssemblyCycle::max_fringe_defects() const {
  fo::Index m = 0;
  for (const auto& p : positions) m = std::max(m, p.statistics.fringe_defects);
  return m;
}

double AssemblyCycle::min_donor_quality() const {
  double m = 1.0;
  for (const auto& p : positions) m = std::min(m, p.statistics.min_donor_quality);
  return m;
}

AssemblyCycle assembly_cycle(SolveCase& c, const AssemblyCycleOptions& options) {
  if (const std::string p = options.validate(); !p.empty()) throw UsageError("--assembly-only: " + p);
  if (!c.unsteady.enabled || !c.unsteady.overset())
    throw UsageError(c.file.string() + ": --assembly-only needs an unsteady overset case (time.steps and two or more "
                     "[component.<name>] tables)");
  const auto t0 = std::chrono::steady_clock::now();
  AssemblyCycle out;
  // As build_unsteady_simulation: the components, their boundaries, the motion tree.
  std::vector<fo::UnsteadyComponent> components = build_unsteady_components(c);
  resolve_boundaries(c, composite_patch_names(components));
  const fo::MotionTree tree = build_motion_tree(c);
  std::vector<long> component_node;
  std::vector<fo::ComponentMesh> meshes;
  for (auto& comp : components) {
    component_node.push_back(comp.motion_node.empty() ? -1L : static_cast<long>(tree.index(comp.motion_node)));
    out.components.push_back(comp.name);
    meshes.push_back({comp.name, std::move(comp.mesh)});
  }
  fo::CompositeMesh composite(std::move(meshes));
  out.cells = composite.mesh().num_cells();
  fo::OversetAssembly assembly(composite, c.boundaries, c.unsteady.options.overset);
  out.setup_seconds = seconds_since(t0);
  for (std::size_t n = 0; n < tree.size(); ++n) {
    out.nodes.push_back(tree.spec(n).name);
    out.laws.push_back(fo::to_string(tree.spec(n).law.kind));
  }

  const double run_duration = c.unsteady.options.steps * c.unsteady.options.dual_time.time_step;
  for (int k = 0; k < options.positions; ++k) {
    AssemblyPosition position;
    position.index = k;
    std::vector<fo::MotionNodeSpec> held;
    for (std::size_t n = 0; n < tree.size(); ++n) {
      const double theta = cycle_angle(tree, n, k, options.positions, run_duration, options);
      position.theta.push_back(theta);
      fo::MotionNodeSpec spec = tree.spec(n);
      spec.law = fo::MotionLaw{};
      spec.law.kind = fo::MotionLawKind::fixed;
      spec.law.theta0 = theta;
      held.push_back(std::move(spec));
    }
    const std::vector<fo::RigidTransform> node_transforms = fo::MotionTree(std::move(held)).transforms(0.0);
    std::vector<fo::RigidTransform> placements;
    for (const long node : component_node)
      placements.push_back(node >= 0 ? node_transforms[static_cast<std::size_t>(node)] : fo::RigidTransform{});
    composite.place_components(placements);
    try {
      assembly.assemble();
    } catch (const fo::OversetError& e) {
      std::ostringstream where;
      where << "position " << k << " of " << options.positions << " (";
      for (std::size_t n = 0; n < out.nodes.size(); ++n)
        where << (n ? ", " : "") << out.nodes[n] << " " << position.theta[n] / kDeg << " deg";
      throw fo::OversetError(where.str() + "): " + e.what());
    }
    position.statistics = assembly.statistics();
    out.positions.push_back(std::move(position));
  }
  return out;
}

std::string format_assembly_cycle(const AssemblyCycle& cycle) {
  std::ostringstream s;
  char line[512];
  s << "overset assembly over one cycle: " << cycle.cells << " cells, components";
  for (const auto& c : cycle.components) s << " " << c;
  s << "; motion nodes";
  for (std::size_t n = 0; n < cycle.nodes.size(); ++n) s << " " << cycle.nodes[n] << " (" << cycle.laws[n] << ")";
  std::snprintf(line, sizeof line, "; setup %.2f s\n", cycle.setup_seconds);
  s << line;
  s << "   k";
  for (const auto& n : cycle.nodes) {
    std::snprintf(line, sizeof line, " %14s", (n + " deg").c_str());
    s << line;
  }
  s << "     field  receptor      hole  orphan  min_quality  low_q  fringe_def  uncovered  ms\n";
  for (const auto& p : cycle.positions) {
    std::snprintf(line, sizeof line, "%4d", p.index);
    s << line;
    for (const double th : p.theta) {
      std::snprintf(line, sizeof line, " %14.4f", th / kDeg);
      s << line;
    }
    const auto& st = p.statistics;
    std::snprintf(line, sizeof line, " %9lld %9lld %9lld %7lld  %11.4f %6lld %11lld %10lld %5.0f\n",
                  static_cast<long long>(st.field_cells), static_cast<long long>(st.receptor_cells),
                  static_cast<long long>(st.hole_cells), static_cast<long long>(st.orphan_cells), st.min_donor_quality,
                  static_cast<long long>(st.low_quality_stencils), static_cast<long long>(st.fringe_defects),
                  static_cast<long long>(st.uncovered_cells), 1e3 * st.assembly_seconds);
    s << line;
  }
  std::snprintf(line, sizeof line, "%s: max orphans %lld over %zu positions, min donor quality %.4f, max fringe defects %lld\n",
                cycle.max_orphans() == 0 ? "PASS" : "FAIL", static_cast<long long>(cycle.max_orphans()),
                cycle.positions.size(), cycle.min_donor_quality(), static_cast<long long>(cycle.max_fringe_defects()));
  s << line;
  return s.str();
}

nlohmann::json assembly_cycle_json(const AssemblyCycle& cycle) {
  nlohmann::json j;
  j["cells"] = cycle.cells;
  j["components"] = cycle.components;
  j["motion_nodes"] = cycle.nodes;
  j["motion_laws"] = cycle.laws;
  j["setup_s"] = cycle.setup_seconds;
  j["max_orphans"] = cycle.max_orphans();
  j["min_donor_quality"] = cycle.min_donor_quality();
  j["max_fringe_defects"] = cycle.max_fringe_defects();
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& p : cycle.positions) {
    const auto& st = p.statistics;
    nlohmann::json r;
    r["index"] = p.index;
    std::vector<double> deg;
    for (const double th : p.theta) deg.push_back(th / kDeg);
    r["theta_deg"] = deg;
    r["field_cells"] = st.field_cells;
    r["receptor_cells"] = st.receptor_cells;
    r["hole_cells"] = st.hole_cells;
    r["orphan_cells"] = st.orphan_cells;
    r["min_donor_quality"] = st.min_donor_quality;
    r["low_quality_stencils"] = st.low_quality_stencils;
    r["fringe_defects"] = st.fringe_defects;
    r["uncovered_cells"] = st.uncovered_cells;
    r["assembly_s"] = st.assembly_seconds;
    rows.push_back(std::move(r));
  }
  j["positions"] = std::move(rows);
  return j;
}

}  // namespace wingrock::cli
