#include "wingrock/fullorder/pseudo_time_solver.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "krylov.hpp"
#include "wingrock/fullorder/block_sparse_matrix.hpp"
#include "wingrock/fullorder/turbulence_model.hpp"

namespace wingrock::fullorder {

std::string PseudoTimeOptions::validate() const {
  if (!(cfl_start > 0.0)) return "cfl_start must be > 0";
  if (!(cfl_max >= cfl_start)) return "cfl_max must be >= cfl_start";
  if (!(cfl_growth >= 1.0)) return "cfl_growth must be >= 1";
  if (!(cfl_backoff > 0.0 && cfl_backoff < 1.0)) return "cfl_backoff must be in (0, 1)";
  if (max_backoffs < 1) return "max_backoffs must be >= 1";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(residual_drop_orders > 0.0)) return "residual_drop_orders must be > 0";
  if (gmres_restart < 1 || gmres_max_iterations < 1) return "gmres_restart and gmres_max_iterations must be >= 1";
  if (!(gmres_tolerance > 0.0 && gmres_tolerance < 1.0)) return "gmres_tolerance must be in (0, 1)";
  if (krylov_operator != "matrix_free" && krylov_operator != "first_order")
    return "krylov_operator must be \"matrix_free\" or \"first_order\"";
  return {};
}

PseudoTimeSolver::PseudoTimeSolver(FlowResidual& residual, const PseudoTimeOptions& options)
    : residual_(residual), options_(options) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument("pseudo-time options: " + problem);
}

void PseudoTimeSolver::set_source(std::vector<FlowVector> integrated_source) {
  if (!integrated_source.empty() &&
      integrated_source.size() != static_cast<std::size_t>(residual_.mesh().num_cells()))
    throw std::invalid_argument("set_source: one source vector per cell expected");
  source_ = std::move(integrated_source);
}

void PseudoTimeSolver::set_time_term(std::vector<double> diagonal) {
  if (!diagonal.empty() && diagonal.size() != static_cast<std::size_t>(residual_.mesh().num_cells()))
    throw std::invalid_argument("set_time_term: one coefficient per cell expected");
  time_term_ = std::move(diagonal);
}

void PseudoTimeSolver::set_constraint(CellConstraint constraint) {
  if (!constraint.fixed.empty()) {
    if (constraint.fixed.size() != static_cast<std::size_t>(residual_.mesh().num_cells()))
      throw std::invalid_argument("set_constraint: one flag per cell expected");
    if (!constraint.apply) throw std::invalid_argument("set_constraint: the apply callback is missing");
  }
  const std::size_t nc = static_cast<std::size_t>(residual_.mesh().num_cells());
  if (constraint.offsets.size() != constraint.rows.size() + 1 || constraint.offsets.front() != 0 ||
      constraint.cells.size() != constraint.weights.size() ||
      static_cast<std::size_t>(constraint.offsets.back()) != constraint.cells.size())
    throw std::invalid_argument("set_constraint: the coupling CSR (rows, offsets, cells, weights) is inconsistent");
  for (Index r : constraint.rows)
    if (r < 0 || static_cast<std::size_t>(r) >= nc || constraint.fixed.empty() || !constraint.fixed[static_cast<std::size_t>(r)])
      throw std::invalid_argument("set_constraint: coupling row " + std::to_string(r) + " is not a fixed cell");
  for (Index d : constraint.cells)
    if (d < 0 || static_cast<std::size_t>(d) >= nc)
      throw std::invalid_argument("set_constraint: coupling donor " + std::to_string(d) + " is not a cell");
  constraint_ = std::move(constraint);
}

namespace {

// L2 norm over all equations, each scaled by its free-stream flux magnitude (rho c, rho c^2, rho c^3 with
// the free-stream sound speed), so a start whose density residual happens to vanish (uniform flow past a
// wall) is still measured by its momentum and energy residuals.
double scaled_norm(std::span<const FlowVector> r, const FlowVector& scale) {
  double sum = 0.0;
  for (const FlowVector& v : r)
    for (int k = 0; k < kFlowVariables; ++k) sum += (v[k] / scale[k]) * (v[k] / scale[k]);
  return std::sqrt(sum);
}

}  // namespace

PseudoTimeResult PseudoTimeSolver::solve(std::vector<FlowVector>& u,
                                         const std::function<bool(const IterationReport&)>& progress,
                                         const PseudoTimeState& start) {
  const Mesh& mesh = residual_.mesh();
  const Index nc = mesh.num_cells();
  std::vector<FlowVector> r(u.size()), good = u;
  std::vector<double> radii(u.size());
  BlockSparseMatrix jacobian(mesh);
  BlockIlu0 ilu;
  const Eigen::Index n = static_cast<Eigen::Index>(nc) * kFlowVariables;
  Eigen::VectorXd rhs(n), du(n);

  const FlowVector& w_inf = residual_.free_stream();
  const double c_inf = sound_speed(w_inf, residual_.gas().gamma);
  const FlowVector scale{w_inf[0] * c_inf, w_inf[0] * c_inf * c_inf, w_inf[0] * c_inf * c_inf, w_inf[0] * c_inf * c_inf,
                         w_inf[0] * c_inf * c_inf * c_inf};
  const bool constrained = !constraint_.fixed.empty();
  auto is_fixed = [&](std::size_t c) { return constrained && constraint_.fixed[c] != 0; };
  // r = R(U) + a U - S, zero on imposed cells.
  std::vector<FlowVector> raw(u.size());  // R(U) of the last evaluation
  auto evaluate = [&](std::span<const FlowVector> state) {
    residual_.evaluate(state, raw);
    r = raw;
    if (!source_.empty())
      for (std::size_t c = 0; c < r.size(); ++c)
        for (int k = 0; k < kFlowVariables; ++k) r[c][k] -= source_[c][k];
    if (!time_term_.empty())
      for (std::size_t c = 0; c < r.size(); ++c)
        for (int k = 0; k < kFlowVariables; ++k) r[c][k] += time_term_[c] * state[c][k];
    if (constrained)
      for (std::size_t c = 0; c < r.size(); ++c)
        if (is_fixed(c)) r[c] = FlowVector{};
    return scaled_norm(r, scale);
  };
  auto impose = [&]() {
    if (!constrained) return;
    constraint_.apply(u, turbulence_ ? turbulence_->state() : std::span<double>{});
  };

  PseudoTimeResult result;
  impose();
  good = u;
  double current = evaluate(u);
  // RANS: mu_t from the model's state at this mean flow, then the residual with it (the same operations
  // as at the end of an iteration, so a resumed run continues bit for bit).
  double turbulence_current = 0.0;
  std::vector<double> good_turbulence;
  if (turbulence_) {
    turbulence_->update_eddy_viscosity();
    current = evaluate(u);
    turbulence_current = turbulence_->residual_norm();
    good_turbulence.assign(turbulence_->state().begin(), turbulence_->state().end());
  }
  if (!std::isfinite(current) || !std::isfinite(turbulence_current))
    throw std::domain_error("pseudo-time solver: the initial residual is not finite");
  const double first = start.reference_residual > 0.0 ? start.reference_residual : current;
  const double turbulence_first =
      start.turbulence_reference_residual > 0.0 ? start.turbulence_reference_residual : turbulence_current;
  auto turbulence_drop = [&](double value) {
    if (!turbulence_) return options_.residual_drop_orders;
    if (turbulence_first == 0.0 || value == 0.0) return std::numeric_limits<double>::infinity();
    return std::log10(turbulence_first / value);
  };
  double cfl = start.cfl > 0.0 ? start.cfl : options_.cfl_start;
  int backoffs = start.backoffs;
  auto record_state = [&](int iteration) {
    result.state = PseudoTimeState{iteration, cfl, first, backoffs, turbulence_first};
  };
  record_state(start.iteration);
  result.iterations = start.iteration;
  if ((first == 0.0 || current == 0.0) && turbulence_drop(turbulence_current) >= options_.residual_drop_orders) {
    result.converged = true;
    result.stop_reason = "converged";
    return result;
  }
  result.drop_orders = std::log10(first / current);
  if (result.drop_orders >= options_.residual_drop_orders &&
      turbulence_drop(turbulence_current) >= options_.residual_drop_orders) {
    result.converged = true;
    result.stop_reason = "converged";
    return result;
  }
  for (int it = start.iteration + 1; it <= options_.max_iterations; ++it) {
    residual_.spectral_radii(radii);
    jacobian.set_zero();
    residual_.add_jacobian(jacobian);
    // The diagonal of the operator: V/dtau (+ a for dual time); identity on imposed cells.
    std::vector<double> diagonal(static_cast<std::size_t>(nc));
    for (std::size_t c = 0; c < diagonal.size(); ++c)
      diagonal[c] = radii[c] / cfl + (time_term_.empty() ? 0.0 : time_term_[c]);
    for (Index c = 0; c < nc; ++c) jacobian.add_to_diagonal(c, diagonal[static_cast<std::size_t>(c)]);
    if (constrained)
      for (Index c = 0; c < nc; ++c) {
        if (!is_fixed(static_cast<std::size_t>(c))) continue;
        for (Index p = jacobian.row_offsets()[static_cast<std::size_t>(c)];
             p < jacobian.row_offsets()[static_cast<std::size_t>(c) + 1]; ++p)
          jacobian.block(p).fill(0.0);
        jacobian.add_to_diagonal(c, 1.0);
      }
    for (Index c = 0; c < nc; ++c)
      for (int k = 0; k < kFlowVariables; ++k) rhs[c * kFlowVariables + k] = -r[static_cast<std::size_t>(c)][k];
    ilu.factorize(jacobian);
    const bool matrix_free = options_.krylov_operator == "matrix_free";
    std::vector<FlowVector> base_r;
    double u_norm = 0.0;
    if (matrix_free) {
      base_r = raw;  // R(U) itself: the source and the time term are added separately
      for (const FlowVector& v : u)
        for (double x : v) u_norm += x * x;
      u_norm = std::sqrt(u_norm);
    }
    std::vector<FlowVector> up(u.size()), rp(u.size());
    // Implicit overset coupling: y_r = x_r - sum_d w_rd x_d on the coupled fixed rows (their rows are
    // the identity in both operators before this).
    auto couple = [&](std::span<const double> x, std::span<double> y) {
      const auto& cc = constraint_;
      for (std::size_t k = 0; k < cc.rows.size(); ++k) {
        double* yr = &y[static_cast<std::size_t>(cc.rows[k]) * kFlowVariables];
        for (Index j = cc.offsets[k]; j < cc.offsets[k + 1]; ++j) {
          const double wgt = cc.weights[static_cast<std::size_t>(j)];
          const double* xd = &x[static_cast<std::size_t>(cc.cells[static_cast<std::size_t>(j)]) * kFlowVariables];
          for (int q = 0; q < kFlowVariables; ++q) yr[q] -= wgt * xd[q];
        }
      }
    };
    detail::BlockOperator op(n, [&](std::span<const double> x, std::span<double> y) {
      if (!matrix_free) {
        jacobian.multiply(x, y);
        couple(x, y);
        return;
      }
      // (V/dtau + a) x + (R(U + eps x) - R(U)) / eps, eps = sqrt(machine eps) (1 + |U|) / |x|; x on
      // imposed cells
      double x_norm = 0.0;
      for (double v : x) x_norm += v * v;
      x_norm = std::sqrt(x_norm);
      if (x_norm == 0.0) {
        std::fill(y.begin(), y.end(), 0.0);
        return;
      }
      const double eps = 1.4901161193847656e-08 * (1.0 + u_norm) / x_norm;
      for (std::size_t c = 0; c < u.size(); ++c)
        for (int k = 0; k < kFlowVariables; ++k) up[c][k] = u[c][k] + eps * x[c * kFlowVariables + k];
      residual_.evaluate(up, rp);
      for (std::size_t c = 0; c < u.size(); ++c)
        for (int k = 0; k < kFlowVariables; ++k)
          y[c * kFlowVariables + k] = is_fixed(c) ? x[c * kFlowVariables + k]
                                                  : (rp[c][k] - base_r[c][k]) / eps + diagonal[c] * x[c * kFlowVariables + k];
      couple(x, y);
    });
    Eigen::GMRES<detail::BlockOperator, detail::BlockIluPreconditioner> gmres;
    gmres.set_restart(options_.gmres_restart);
    gmres.setMaxIterations(options_.gmres_max_iterations);
    gmres.setTolerance(options_.gmres_tolerance);
    gmres.compute(op);
    gmres.preconditioner().set(&ilu);
    du.setZero();
    du = gmres.solveWithGuess(rhs, du);

    IterationReport report;
    report.iteration = it;
    report.cfl = cfl;
    report.linear_iterations = static_cast<int>(gmres.iterations());
    bool accepted = du.allFinite();
    if (!accepted) report.reason = "the linear solve returned a non-finite update";
    if (accepted) {
      for (Index c = 0; c < nc; ++c)
        for (int k = 0; k < kFlowVariables; ++k) u[static_cast<std::size_t>(c)][k] += du[c * kFlowVariables + k];
      try {
        impose();
        double next = 0.0;
        if (!turbulence_) {
          next = evaluate(u);
          accepted = std::isfinite(next) && next < 1e3 * std::max(current, first);
          if (!accepted) report.reason = "the residual grew to " + std::to_string(next);
        } else {
          // Loose coupling: the turbulence step at the new mean flow (its states and gradients only: the
          // mean-flow residual with the old mu_t would be thrown away), then mu_t and the mean-flow
          // residual with it, which decides acceptance and the CFL.
          residual_.update_state(u);
          const TurbulenceStep step = turbulence_->implicit_step(cfl);
          report.turbulence_residual = step.residual;
          report.turbulence_linear_iterations = step.linear_iterations;
          impose();
          turbulence_->update_eddy_viscosity();
          next = evaluate(u);
          accepted = std::isfinite(next) && std::isfinite(step.residual) && next < 1e3 * std::max(current, first);
          if (!accepted) report.reason = "the residual with the new eddy viscosity grew to " + std::to_string(next);
          turbulence_current = step.residual;
        }
        if (accepted) {
          // Grow the CFL only while the residual falls and the linear solve reached its tolerance: a
          // larger step than the preconditioned Krylov solver can resolve only wastes iterations.
          const bool linear_converged = gmres.error() <= options_.gmres_tolerance;
          if (next < current && linear_converged) cfl = std::min(cfl * options_.cfl_growth, options_.cfl_max);
          else if (!linear_converged) cfl = std::max(cfl / std::sqrt(options_.cfl_growth), options_.cfl_start);
          current = next;
        }
      } catch (const std::domain_error& e) {
        accepted = false;
        report.reason = e.what();
      }
    }
    if (accepted) {
      good = u;
      if (turbulence_) good_turbulence.assign(turbulence_->state().begin(), turbulence_->state().end());
      backoffs = 0;
    } else {
      u = good;
      evaluate(u);
      if (turbulence_) {
        std::copy(good_turbulence.begin(), good_turbulence.end(), turbulence_->state().begin());
        turbulence_->update_eddy_viscosity();
        evaluate(u);
      }
      cfl = std::max(cfl * options_.cfl_backoff, 1e-3);
      report.rejected = true;
      ++backoffs;
    }
    report.residual = current;
    report.drop_orders = std::log10(first / current);
    if (turbulence_) {
      if (report.rejected) report.turbulence_residual = turbulence_current;
      report.turbulence_drop_orders = turbulence_drop(turbulence_current);
    }
    result.history.push_back(report);
    result.iterations = it;
    result.drop_orders = report.drop_orders;
    record_state(it);
    if (progress && !progress(report)) {
      result.stop_reason = "stopped by caller";
      return result;
    }
    if (backoffs >= options_.max_backoffs) {
      result.stop_reason = "diverged: " + std::to_string(backoffs) +
                           " rejected updates in a row (last: " + report.reason + "); the last good state is kept";
      return result;
    }
    if (report.drop_orders >= options_.residual_drop_orders &&
        turbulence_drop(turbulence_current) >= options_.residual_drop_orders) {
      result.converged = true;
      result.stop_reason = "converged";
      return result;
    }
  }
  result.stop_reason = "max_iterations";
  return result;
}

}  // namespace wingrock::fullorder
