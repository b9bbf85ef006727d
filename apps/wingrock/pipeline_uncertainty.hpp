#pragma once
// Uncertainty of the bifurcation results from the identified parameters' covariance.
// Linearised propagation: g_k = d(result)/d(theta_k) by central differences (step = fd_relative_step x the
// standard error of theta_k; one-sided at a bound of the fit's search interval), sigma^2 = g^T Sigma g with
// Sigma the fit covariance (block-diagonal: the alpha groups are fitted independently). A Monte-Carlo
// sample checks it: theta = P(theta_hat + L z), z ~ N(0, I), L L^T = Sigma, P the projection onto the
// search box — the sampling distribution of a bound-constrained least-squares estimate, which is the
// unconstrained one projected onto the box (a parameter on its bound puts about half its samples there).
// Results: the Hopf alpha of the equilibrium branch through phi = 0 (first sign change - to + of the real
// part of a complex eigenvalue pair, scanned then bisected to 1e-10 deg), and the limit-cycle amplitude at
// a given alpha (release from phi0, rtol 1e-10 BDF, attractor classification of dynamics/time_integration).
// Parameters are the [fit.groups] entries of the model file written by `wingrock identify`; supported
// families: lag (tau1_s, tau2_s, Clp, cl_st[<phi>]) — other families give no uncertainty (a message says so).

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wingrock/dynamics/rig_system.hpp"

namespace wingrock::cli {

struct FitParameter {
  int group = 0;            // index of the alpha node in [tables] alpha_deg
  double alpha_deg = 0.0;
  std::string name;         // as in [fit.groups] parameters
  double value = 0.0, std = 0.0;
  // The fit's search interval ([fit.groups] lower/upper; +-inf when not written): perturbed sets stay in
  // it, since the model reader refuses values outside (a lag time below 0).
  double lower = -std::numeric_limits<double>::infinity(), upper = std::numeric_limits<double>::infinity();
};

struct FitCovariance {
  std::vector<FitParameter> parameters;
  Eigen::MatrixXd sigma;    // covariance of all parameters (block-diagonal by group)
};

// Reads the fit report of an identified model file. Throws std::runtime_error naming the file and key
// when a group has no covariance or the family is not supported.
FitCovariance read_fit_covariance(const std::string& model_toml_text, const std::string& source);

// The model file text with parameter values replaced (theta in the order of cov.parameters).
std::string model_with_parameters(const std::string& model_toml_text, const FitCovariance& cov,
                                  const Eigen::VectorXd& theta);

// First Hopf alpha (deg) of the equilibrium through phi = 0 in [from, to]; NaN when none.
double hopf_alpha_deg(const dynamics::RigSystem& system, double from_deg, double to_deg, int scan_points = 200);
// Limit-cycle amplitude (deg) reached from phi0 at alpha; NaN when the attractor is not a limit cycle.
double cycle_amplitude_deg(const dynamics::RigSystem& system, double alpha_deg, double phi0_deg = 20.0,
                           double duration = 150.0);

struct UncertaintyOptions {
  double from_deg = 15.0, to_deg = 35.0;
  double amplitude_alpha_deg = 30.0;  // NaN: no cycle amplitude
  double fd_relative_step = 0.1;  // x standard error
  int monte_carlo = 0;
  unsigned seed = 1;
};

struct UncertaintyResult {
  std::vector<std::string> parameter_labels;  // "alpha 25: tau1_s"
  double hopf_deg = 0.0, hopf_sigma_deg = 0.0;
  std::vector<double> hopf_gradient;          // deg per parameter unit
  double amplitude_deg = 0.0, amplitude_sigma_deg = 0.0;
  std::vector<double> amplitude_gradient;
  int mc_samples = 0;
  int mc_projected = 0;                       // samples with at least one parameter moved onto a bound
  double mc_hopf_mean = 0.0, mc_hopf_std = 0.0, mc_amplitude_mean = 0.0, mc_amplitude_std = 0.0;
  std::vector<double> mc_hopf, mc_amplitude;
};

UncertaintyResult propagate_uncertainty(const std::string& model_toml_text, const std::string& source,
                                        const UncertaintyOptions& options);

}  // namespace wingrock::cli
