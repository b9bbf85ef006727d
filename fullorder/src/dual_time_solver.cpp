#include "wingrock/fullorder/dual_time_solver.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "wingrock/fullorder/grid_motion.hpp"
#include "wingrock/fullorder/turbulence_model.hpp"

namespace wingrock::fullorder {

std::string DualTimeOptions::validate() const {
  if (!(time_step > 0.0) || !std::isfinite(time_step)) return "time_step must be > 0 (s)";
  if (order != 1 && order != 2) return "order must be 1 (BDF1) or 2 (BDF2)";
  if (!(inner_residual_floor >= 0.0)) return "inner_residual_floor must be >= 0";
  if (const std::string problem = inner.validate(); !problem.empty()) return "inner: " + problem;
  return {};
}

namespace {

const DualTimeOptions& checked(const DualTimeOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument("dual time options: " + problem);
  return options;
}

}  // namespace

DualTimeSolver::DualTimeSolver(Mesh& mesh, FlowResidual& residual, NodePositions node_positions,
                               const DualTimeOptions& options, double start_time)
    : mesh_(mesh),
      residual_(residual),
      node_positions_(std::move(node_positions)),
      options_(checked(options)),
      inner_(residual, options.inner) {
  if (&residual.mesh() != &mesh) throw std::invalid_argument("DualTimeSolver: the mesh is not the residual's mesh");
  if (!node_positions_) throw std::invalid_argument("DualTimeSolver: the node-position callback is missing");
  std::vector<Vec3> x = node_positions_(start_time);
  if (x.size() != static_cast<std::size_t>(mesh.num_nodes()))
    throw std::invalid_argument("DualTimeSolver: node_positions(" + std::to_string(start_time) + ") gave " +
                                std::to_string(x.size()) + " positions for " + std::to_string(mesh.num_nodes()) + " nodes");
  mesh_.move_nodes(x);
  residual_.update_geometry();
  residual_.set_face_normal_speeds(std::vector<double>(static_cast<std::size_t>(mesh.num_faces()), 0.0));
  residual_.set_boundary_face_velocities({});
  state_.time = start_time;
  state_.nodes = std::move(x);
  state_.volumes.assign(mesh_.cell_volumes().begin(), mesh_.cell_volumes().end());
}

void DualTimeSolver::resume(DualTimeState state) {
  const auto nn = static_cast<std::size_t>(mesh_.num_nodes()), nc = static_cast<std::size_t>(mesh_.num_cells());
  const bool has_previous = !state.previous_nodes.empty();
  if (state.nodes.size() != nn || state.volumes.size() != nc ||
      (has_previous && (state.previous_nodes.size() != nn || state.previous_volumes.size() != nc ||
                        state.previous.size() != nc)) ||
      (!has_previous && (!state.previous_volumes.empty() || !state.previous.empty())))
    throw std::invalid_argument("DualTimeSolver::resume: the state's node, volume and U^{n-1} sizes do not match the mesh (" +
                                std::to_string(nn) + " nodes, " + std::to_string(nc) + " cells)");
  if (turbulence_ && has_previous &&
      state.previous_turbulence.size() != turbulence_->state().size())
    throw std::invalid_argument("DualTimeSolver::resume: previous_turbulence has " +
                                std::to_string(state.previous_turbulence.size()) + " values, the model " +
                                std::to_string(turbulence_->state().size()));
  mesh_.move_nodes(state.nodes);
  residual_.update_geometry();
  if (turbulence_) turbulence_->update_geometry(options_.update_wall_distance);
  state_ = std::move(state);
}

void DualTimeSolver::set_turbulence(TurbulenceModel* model) {
  turbulence_ = model;
  inner_.set_turbulence(model);
}

void DualTimeSolver::set_constraint(CellConstraint constraint) { inner_.set_constraint(std::move(constraint)); }

void DualTimeSolver::finish_step(const std::vector<FlowVector>& u_n, std::vector<double> turbulence_n,
                                 std::vector<Vec3> x_new, std::span<const double> v_new) {
  state_.previous = u_n;
  if (turbulence_) state_.previous_turbulence = std::move(turbulence_n);
  state_.previous_nodes = std::move(state_.nodes);
  state_.nodes = std::move(x_new);
  state_.previous_volumes = std::move(state_.volumes);
  state_.volumes.assign(v_new.begin(), v_new.end());
  state_.step += 1;
  state_.time += options_.time_step;
}

// The scaled norm of R(U) + a U - S as PseudoTimeSolver measures it (each equation over its free-stream
// flux rho c, rho c^2, rho c^3), with the time term and source of the current step.
double DualTimeSolver::scaled_unsteady_residual(const std::vector<FlowVector>& u) {
  std::vector<FlowVector> r(u.size());
  residual_.evaluate(u, r);
  const FlowVector& w = residual_.free_stream();
  const double c = sound_speed(w, residual_.gas().gamma);
  const FlowVector scale{w[0] * c, w[0] * c * c, w[0] * c * c, w[0] * c * c, w[0] * c * c * c};
  double sum = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i)
    for (int k = 0; k < kFlowVariables; ++k) {
      const double v = (r[i][k] + time_diagonal_[i] * u[i][k] - time_source_[i][k]) / scale[k];
      sum += v * v;
    }
  return std::sqrt(sum);
}

DualTimeStepReport DualTimeSolver::step(std::vector<FlowVector>& u,
                                        const std::function<bool(const IterationReport&)>& inner_progress) {
  const auto started = std::chrono::steady_clock::now();
  const auto nc = static_cast<std::size_t>(mesh_.num_cells());
  if (u.size() != nc)
    throw std::invalid_argument("DualTimeSolver::step: " + std::to_string(u.size()) + " states for " +
                                std::to_string(nc) + " cells");
  const double dt = options_.time_step;
  const bool bdf2 = options_.order == 2 && !state_.previous.empty();
  const double t_new = state_.time + dt;
  DualTimeStepReport report;
  report.step = state_.step + 1;
  report.time = t_new;
  report.order = bdf2 ? 2 : 1;

  // 1-2. Move the mesh; grid velocities from the swept volumes.
  std::vector<Vec3> x_new = node_positions_(t_new);
  if (x_new.size() != static_cast<std::size_t>(mesh_.num_nodes()))
    throw std::invalid_argument("DualTimeSolver: node_positions(" + std::to_string(t_new) + ") gave " +
                                std::to_string(x_new.size()) + " positions for " + std::to_string(mesh_.num_nodes()) +
                                " nodes");
  mesh_.move_nodes(x_new);
  residual_.update_geometry();
  if (turbulence_) turbulence_->update_geometry(options_.update_wall_distance);
  GridVelocities velocities =
      grid_velocities(mesh_, state_.nodes, bdf2 ? std::span<const Vec3>(state_.previous_nodes) : std::span<const Vec3>{}, dt);
  const std::vector<double> defect =
      gcl_defect(mesh_, velocities.normal_speeds, state_.volumes,
                 bdf2 ? std::span<const double>(state_.previous_volumes) : std::span<const double>{}, dt);
  const std::span<const double> v_new = mesh_.cell_volumes();
  for (std::size_t c = 0; c < nc; ++c) report.max_gcl_defect = std::max(report.max_gcl_defect, std::abs(defect[c]) / v_new[c]);
  residual_.set_face_normal_speeds(std::move(velocities.normal_speeds));
  residual_.set_boundary_face_velocities(std::move(velocities.boundary_face_velocities));

  // 3. The layers above (overset re-assembly, newly uncovered cells).
  std::vector<double> turbulence_previous_scratch;
  if (after_motion_) {
    TimeLevels levels;
    levels.step = report.step;
    levels.time = t_new;
    levels.u = u;
    if (bdf2) levels.previous = state_.previous;
    if (turbulence_) {
      levels.turbulence = turbulence_->state();
      if (bdf2) levels.previous_turbulence = state_.previous_turbulence;
    }
    after_motion_(levels);
  }

  // 4. The BDF time term and the inner iterations.
  const std::vector<FlowVector> u_n = u;
  std::vector<double> diagonal(nc);
  std::vector<FlowVector> source(nc);
  const std::span<const double> v_n = state_.volumes;
  for (std::size_t c = 0; c < nc; ++c) {
    if (bdf2) {
      diagonal[c] = 3.0 * v_new[c] / (2.0 * dt);
      const double vm = state_.previous_volumes[c];
      for (int k = 0; k < kFlowVariables; ++k)
        source[c][k] = (4.0 * v_n[c] * u_n[c][k] - vm * state_.previous[c][k]) / (2.0 * dt);
    } else {
      diagonal[c] = v_new[c] / dt;
      for (int k = 0; k < kFlowVariables; ++k) source[c][k] = v_n[c] * u_n[c][k] / dt;
    }
  }
  std::vector<double> turbulence_n;
  if (turbulence_) {
    turbulence_n.assign(turbulence_->state().begin(), turbulence_->state().end());
    const std::size_t nv = static_cast<std::size_t>(turbulence_->num_variables());
    std::vector<double> t_diagonal(turbulence_n.size()), t_source(turbulence_n.size());
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t k = 0; k < nv; ++k) {
        const std::size_t i = c * nv + k;
        t_diagonal[i] = diagonal[c];
        t_source[i] = bdf2 ? v_new[c] * (4.0 * turbulence_n[i] - state_.previous_turbulence[i]) / (2.0 * dt)
                           : v_new[c] * turbulence_n[i] / dt;
      }
    turbulence_->set_time_term(std::move(t_diagonal), std::move(t_source));
  }
  time_diagonal_ = diagonal;
  time_source_ = source;
  inner_.set_time_term(std::move(diagonal));
  inner_.set_source(std::move(source));

  bool floor_reached = false, caller_stopped = false;
  const double floor = options_.inner_residual_floor;
  // A step whose initial guess already meets the floor (a uniform flow on a GCL-consistent moving mesh)
  // needs no inner iteration: one evaluation of R* instead of a Jacobian and Krylov solve on round-off.
  if (floor > 0.0 && !turbulence_) {
    const double start = scaled_unsteady_residual(u);
    if (start < floor) {
      report.inner_converged = true;
      report.inner_stop_reason = "floor";
      report.inner_residual = start;
      finish_step(u_n, {}, std::move(x_new), v_new);
      report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      return report;
    }
  }
  auto progress = [&](const IterationReport& r) {
    if (inner_progress && !inner_progress(r)) {
      caller_stopped = true;
      return false;
    }
    if (floor > 0.0 && !r.rejected && r.residual < floor && (!turbulence_ || r.turbulence_residual < floor)) {
      floor_reached = true;
      return false;
    }
    return true;
  };
  const PseudoTimeResult inner = inner_.solve(u, progress);
  if (inner.stop_reason.rfind("diverged", 0) == 0)
    throw std::runtime_error("dual time step " + std::to_string(report.step) + " (t = " + std::to_string(t_new) +
                             " s): the inner iterations " + inner.stop_reason);
  report.inner_iterations = inner.iterations;
  report.inner_drop_orders = inner.drop_orders;
  report.inner_residual = inner.history.empty() ? 0.0 : inner.history.back().residual;
  report.inner_converged = inner.converged || floor_reached;
  report.inner_stop_reason = floor_reached && !caller_stopped ? "floor" : inner.stop_reason;

  // 5. Shift the levels.
  finish_step(u_n, std::move(turbulence_n), std::move(x_new), v_new);
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

}  // namespace wingrock::fullorder
