#pragma once
// Output-error fit of the lag family (rom::LagModel) to campaign records, per alpha group:
//   Cl = Cl_v + Cl_p p_hat,   tau1 dCl_v/dt + Cl_v = Cl_st(phi - tau2 p),   p_hat = p b / (2 V).
//
// Records are grouped by sting angle (alpha within options.alpha_tolerance). In each group:
//   - static records give equation-error residuals Cl_st(phi_i) - Cl_i with the group's row of the
//     static table (PCHIP in phi on one phi grid shared by every group, as rom::StaticTable requires);
//   - forced and free records give output-error residuals: Cl_v is simulated through the MEASURED phi(t)
//     and p(t) (the record's p column, else dphi/dt, see record_signals.hpp) by the exact update of the
//     linear ODE for u = Cl_st(phi - tau2 p) piecewise linear between samples (simulate_lag_response),
//     and Cl_model(t_k) - Cl(t_k) is the residual of every sample;
//   - rotary records are not used (listed in LagFitResult::ignored_records).
// Stages: (1) the static row from the static records alone (least squares on the node values);
// (2) an NLopt global search of the summed squares over the (tau1, tau2, Clp) box with the static row
// held and free initial states at their least-squares values (closed form: Cl is affine in Cl_v(t0));
// (3) a Ceres Levenberg-Marquardt polish of everything free (tau1,
// tau2, Clp, free initial states, and the static row with fit_static) with automatic derivatives and the
// options' robust loss (with per-record weighting, a second polish with each record's residuals
// divided by its noise level); (4) covariance by ceres::Covariance at the optimum scaled by
// sigma^2 = (weighted) SSR / (n - k), standard errors, correlations, NRMSE per record, AIC/BIC and hold-out
// records simulated with the fitted parameters.
//
// Counting: n = dynamic samples + static points of the fitted records; k = 3 + the static row's node
// count (it is estimated from these data in every case) + the free initial states. Without fit_static
// the standard errors of tau1, tau2, Clp are conditional on the static row (its own uncertainty is not
// propagated); AlphaFit::parameters then lists tau1_s, tau2_s, Clp only. Free initial states are
// nuisance parameters: counted in k, not listed in AlphaFit::parameters (their correlations with the
// listed ones are marginalised out, i.e. the listed block of the full covariance is used).
//
// Units: SI, radians, seconds. tau1, tau2 in s; Clp per unit p_hat; the p_hat of a record uses its own
// span and speed (the rig's when a record leaves them NaN). The time constants are in seconds, so
// records at another speed than the rig's describe another model: keep one speed per fit.
//
// Debug: with the environment variable WINGROCK_DEBUG_LAGFIT set, the wall and CPU time of each stage
// of each group go to stderr.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wingrock/datasets/campaign.hpp"
#include "wingrock/identification/estimate.hpp"
#include "wingrock/identification/fit_report.hpp"
#include "wingrock/rom/lag_model.hpp"
#include "wingrock/rom/rig_parameters.hpp"

namespace wingrock::identification {

// Initial Cl_v of each dynamic record:
//   steady    Cl_v(t0) = Cl_st(phi(t0) - tau2 p(t0))  (a record that starts from rest or steady flow);
//   free      one free initial state per record (forced records cut out of a periodic run);
//   automatic free for forced records, steady for free-to-roll records (released from rest).
enum class LagInitialState { automatic, steady, free };

struct LagFitOptions {
  // Free parameters: tau1, tau2 and Clp always; with fit_static also every node value of the static
  // rows (fitted jointly to the static and the dynamic records). Default on: with the row held at its
  // static-data fit, noise in the static points biases the split between tau1 and tau2 while the
  // (conditional) standard errors stay small — a confident wrong answer (docs/verification/lag-fit.md).
  bool fit_static = true;

  // Search box (also the bounds of the polish). SI: s, s, per p_hat.
  double tau1_min = 1e-4;   // s, > 0 (the lag model needs tau1 > 0)
  double tau1_max = 0.5;    // s, > tau1_min
  double tau2_min = 0.0;    // s, >= 0 (model files require tau2 >= 0)
  double tau2_max = 0.5;    // s, > tau2_min
  double clp_min = -2.0;    // per p_hat
  double clp_max = 2.0;     // per p_hat, > clp_min
  // Start of the polish when global_algorithm = "none" (inside the box).
  double tau1_initial = 0.01;  // s
  double tau2_initial = 0.01;  // s
  double clp_initial = 0.0;    // per p_hat

  // Roll-angle nodes (rad, strictly increasing, >= 2) of the static table, shared by every alpha group.
  // Empty: derived from the static records — their distinct phi values (merged within 1e-6 rad) when
  // every group has static points at all of them, else max_derived_grid_points (at most the smallest
  // number of distinct static phi values of a group) equally spaced over the phi range that every
  // group's static records cover.
  std::vector<double> phi_grid;
  int max_derived_grid_points = 25;  // >= 2

  LagInitialState initial_state = LagInitialState::automatic;

  // Global search by NLopt: "GN_DIRECT_L" (default), "GN_CRS2_LM" or "none" (polish from the
  // *_initial values).
  std::string global_algorithm = "GN_DIRECT_L";
  int global_max_evaluations = 300;  // > 0
  unsigned global_seed = 1;          // NLopt's random seed (GN_CRS2_LM)

  // Ceres polish.
  std::string robust_loss = "none";  // "none" | "huber" | "cauchy"
  double robust_loss_scale = 1e-3;   // Cl units, > 0 (the residual size where the loss bends)
  int max_iterations = 100;          // > 0
  double function_tolerance = 1e-12;  // > 0, Ceres' relative cost change for convergence
  // "per_record": after a first polish, each record's residuals are divided by its own noise level
  // sigma_r (sigma_r^2 = SSR_r / (N_r - h_r), h_r the record's share of the fitted degrees of freedom
  // from the leverages), and the polish is repeated, so records of different noise (static and
  // dynamic rigs, small and large amplitudes) weigh by their information and the covariance is right
  // for each. "uniform" (default): one noise level for the group (plain least squares). Measured on
  // the recovery campaign of docs/verification/lag-fit.md, per_record stays within 2 sigma but is
  // less accurate for tau2 (it favours the small, nearly linear records) and shifts the correlations.
  std::string record_weighting = "uniform";

  IdentifiabilityOptions identifiability;

  // Names of records simulated with the fitted parameters of their group but not fitted.
  std::vector<std::string> holdout;
  // Sting angles (rad) of the groups to fit; empty = every group. A listed alpha without records is an
  // error.
  std::vector<double> alphas;
  double alpha_tolerance = 1e-6;  // rad, > 0: records whose alpha differ by less share a group

  // Empty when valid, else the first broken constraint ("tau1_min must be > 0, got 0").
  std::string validate() const;
};

// Initial Cl_v of one dynamic record of a group: the fitted free state, or the steady start.
// Hold-out records with a free initial state get the least-squares one for the fitted parameters
// (Cl is affine in Cl_v(t0), so it is exact and cheap); it is a nuisance, not a model parameter.
struct LagInitialStateEstimate {
  std::string record;
  double cl_v0 = 0.0;
  bool free = false;
};

// What the fit found at one sting angle (the parameters of AlphaFit, as numbers to build a model from).
struct LagAlphaEstimate {
  double alpha = 0.0;  // rad
  Estimate tau1;       // s
  Estimate tau2;       // s
  Estimate clp;        // per p_hat
  std::vector<double> cl_static;      // Cl_st on LagFitResult::phi_grid
  std::vector<double> cl_static_std;  // standard errors of cl_static (NaN without fit_static)
  std::vector<std::string> records;          // fitted records of the group
  std::vector<std::string> holdout_records;  // simulated, not fitted
  std::vector<LagInitialStateEstimate> initial_states;  // every dynamic record (fit and hold-out)
  double global_ssr = 0.0;      // summed squares after the global search (before the polish)
  int global_evaluations = 0;   // objective evaluations of the global search
  int polish_iterations = 0;    // Ceres iterations
  int residual_evaluations = 0; // Ceres residual evaluations (without Jacobian)
  int jacobian_evaluations = 0; // Ceres residual + Jacobian evaluations
};

struct LagFitResult {
  FitReport report;                        // family "lag", one AlphaFit per group, alpha increasing
  std::vector<LagAlphaEstimate> estimates;  // same order as report.groups
  std::vector<double> phi_grid;            // rad, nodes of the static table
  rom::RigParameters rig;                  // the rig passed in (for writing the model file)
  std::vector<std::string> records_used;     // every fitted record
  std::vector<std::string> holdout_records;  // every hold-out record
  std::vector<std::string> ignored_records;  // rotary records, and records outside options.alphas
  LagFitOptions options;                   // as used (with the derived phi grid filled in)
};

// Fits the lag model to `records` (see the top of this file). `rig` supplies span and speed for records
// that leave them NaN, and is returned in the result. Throws std::invalid_argument naming the broken
// constraint or the record for invalid options, an invalid rig, a hold-out name or alpha that matches
// no record, a group without static records or without dynamic records to fit, or a record without
// the columns its kind needs; std::runtime_error when the optimiser fails.
LagFitResult fit_lag_model(std::span<const datasets::Record> records, const rom::RigParameters& rig,
                           const LagFitOptions& options = {});

// The identified model. Several groups: cl_p, tau1 and tau2 are tables over alpha with one node per
// group and the static table has one row per group, interpolated linearly in alpha (clamped outside).
// One group: cl_p, tau1 and tau2 are scalars and the static table holds the group's row twice, at
// alpha -+ 1 deg (a rom::StaticTable needs two alpha nodes; Cl_st is then the same at every alpha).
// Throws std::invalid_argument for a result without groups.
std::unique_ptr<rom::LagModel> make_lag_model(const LagFitResult& result);

// Cl of the fitted model along `record` (forced or free), simulated exactly as the fit does, with the
// group whose alpha is nearest the record's (within options.alpha_tolerance, else
// std::invalid_argument) and the record's fitted initial state when it had a free one, else the
// steady start. For plots of model against data and hold-out checks.
std::vector<double> simulate_lag_record(const LagFitResult& result, const datasets::Record& record);

// The simulation kernel: x(t_k) of tau1 dx/dt + x = u(t) for u linear between the samples (t_k, u_k),
// from x(t_0) = x0, by the exact update
//   x_{k+1} = a (x_k - u_k) + u_{k+1} - (u_{k+1} - u_k) (tau1 / h) (1 - a),   a = exp(-h / tau1),
// h = t_{k+1} - t_k. Exact (to rounding) for piecewise-linear u. tau1 > 0; t strictly increasing.
// Throws std::invalid_argument for mismatched sizes, empty input or tau1 <= 0.
std::vector<double> simulate_lag_response(std::span<const double> t, std::span<const double> u, double tau1,
                                          double x0);

}  // namespace wingrock::identification
