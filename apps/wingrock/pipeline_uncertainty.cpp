#include "wingrock/pipeline_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <toml++/toml.h>

#include "wingrock/dynamics/equilibrium.hpp"
#include "wingrock/dynamics/time_integration.hpp"
#include "wingrock/model_setup.hpp"
#include "wingrock/rom/model_file.hpp"

namespace wingrock::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number_of(const toml::node* n) {
  if (!n) return kNaN;
  if (auto v = n->value<double>()) return *v;
  return kNaN;
}

// A bound of the search interval: a number (inf/nan as TOML writes them); `none` when absent or nan.
double bound_of(const toml::node* n, double none) {
  const double v = number_of(n);
  return std::isnan(v) ? none : v;
}

std::unique_ptr<dynamics::RigSystem> system_from_text(const std::string& text) {
  rom::ModelDefinition d = rom::parse_model(text, "<perturbed model>");
  return std::make_unique<dynamics::RigSystem>(d.rig, std::move(d.model), 0.0);
}

// Largest real part of a complex eigenvalue pair of the equilibrium near `guess` at alpha; updates guess.
bool oscillatory_growth(const dynamics::RigSystem& system, double alpha_deg, dynamics::Vector& guess, double& mu) {
  dynamics::Vector lambda = system.default_parameters();
  lambda[dynamics::RigSystem::kAlpha] = alpha_deg * kRadPerDeg;
  auto x = dynamics::solve_equilibrium(system, guess, lambda);
  if (!x) return false;
  guess = *x;
  const int n = system.dimension();
  dynamics::Matrix j(n, n);
  system.jacobian(*x, lambda, j);
  Eigen::EigenSolver<dynamics::Matrix> es(j, false);
  mu = -std::numeric_limits<double>::infinity();
  bool any = false;
  for (int i = 0; i < n; ++i) {
    const auto ev = es.eigenvalues()[i];
    if (std::abs(ev.imag()) > 1e-9 * (1.0 + std::abs(ev.real()))) {
      mu = std::max(mu, ev.real());
      any = true;
    }
  }
  return any;
}

}  // namespace

FitCovariance read_fit_covariance(const std::string& text, const std::string& source) {
  toml::table t;
  try {
    t = toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(source + ": " + std::string(e.description()));
  }
  const std::string kind = t["kind"].value_or(std::string());
  if (kind != "lag")
    throw std::runtime_error(source + ": uncertainty propagation supports the lag family, got kind '" + kind + "'");
  const toml::array* groups = t["fit"]["groups"].as_array();
  if (!groups || groups->empty()) throw std::runtime_error(source + ": no [[fit.groups]] (not written by wingrock identify?)");
  FitCovariance cov;
  std::vector<Eigen::MatrixXd> blocks;
  int gi = 0;
  for (const auto& node : *groups) {
    const toml::table* g = node.as_table();
    const double alpha = number_of(g->get("alpha_deg"));
    const toml::array* names = (*g)["parameters"].as_array();
    const toml::array* values = (*g)["value"].as_array();
    const toml::array* stds = (*g)["std"].as_array();
    const toml::array* c = (*g)["covariance"].as_array();
    const toml::array* lower = (*g)["lower"].as_array();
    const toml::array* upper = (*g)["upper"].as_array();
    if (!names || !values || !stds || !c || c->size() != names->size())
      throw std::runtime_error(source + ": fit.groups[" + std::to_string(gi) + "] (alpha " + format_number(alpha) +
                               " deg): no covariance");
    const int k = static_cast<int>(names->size());
    Eigen::MatrixXd b(k, k);
    for (int i = 0; i < k; ++i) {
      FitParameter p;
      p.group = gi;
      p.alpha_deg = alpha;
      p.name = (*names)[static_cast<std::size_t>(i)].value_or(std::string());
      p.value = number_of(values->get(static_cast<std::size_t>(i)));
      p.std = number_of(stds->get(static_cast<std::size_t>(i)));
      if (lower && lower->size() == names->size()) p.lower = bound_of(lower->get(static_cast<std::size_t>(i)), p.lower);
      if (upper && upper->size() == names->size()) p.upper = bound_of(upper->get(static_cast<std::size_t>(i)), p.upper);
      cov.parameters.push_back(p);
      const toml::array* row = (*c)[static_cast<std::size_t>(i)].as_array();
      for (int j = 0; j < k; ++j) {
        const double v = row ? number_of(row->get(static_cast<std::size_t>(j))) : kNaN;
        if (!std::isfinite(v))
          throw std::runtime_error(source + ": fit.groups[" + std::to_string(gi) + "].covariance[" + std::to_string(i) +
                                   "][" + std::to_string(j) + "] is not a finite number");
        b(i, j) = v;
      }
    }
    blocks.push_back(b);
    ++gi;
  }
  const int n = static_cast<int>(cov.parameters.size());
  cov.sigma = Eigen::MatrixXd::Zero(n, n);
  int at = 0;
  for (const auto& b : blocks) {
    cov.sigma.block(at, at, b.rows(), b.cols()) = b;
    at += static_cast<int>(b.rows());
  }
  return cov;
}

std::string model_with_parameters(const std::string& text, const FitCovariance& cov, const Eigen::VectorXd& theta) {
  toml::table t = toml::parse(std::string_view(text), std::string_view("<model>"));
  const std::size_t ngroups = t["tables"]["alpha_deg"].as_array() ? t["tables"]["alpha_deg"].as_array()->size() : 1;
  auto set_coefficient = [&](const std::string& key, int group, double v) {
    toml::node* n = t["coefficients"][key].node();
    if (!n) throw std::runtime_error("model: no coefficients." + key);
    if (auto* a = n->as_array()) {
      if (a->size() == ngroups && static_cast<std::size_t>(group) < a->size()) {
        (*a)[static_cast<std::size_t>(group)].as_floating_point()->get() = v;
      } else {
        for (auto& e : *a) e.as_floating_point()->get() = v;  // one group fitted: same value at every node
      }
    } else {
      t["coefficients"].as_table()->insert_or_assign(key, v);
    }
  };
  toml::array* phis = t["static"]["phi_deg"].as_array();
  toml::array* rows = t["static"]["cl"].as_array();
  for (std::size_t i = 0; i < cov.parameters.size(); ++i) {
    const FitParameter& p = cov.parameters[i];
    const double v = theta[static_cast<Eigen::Index>(i)];
    if (p.name == "tau1_s") set_coefficient("tau1", p.group, v);
    else if (p.name == "tau2_s") set_coefficient("tau2", p.group, v);
    else if (p.name == "Clp") set_coefficient("cl_p", p.group, v);
    else if (p.name.rfind("cl_st[", 0) == 0) {
      const double phi = std::stod(p.name.substr(6));
      if (!phis || !rows) throw std::runtime_error("model: no [static] table for " + p.name);
      std::size_t k = phis->size();
      for (std::size_t j = 0; j < phis->size(); ++j)
        if (std::abs(number_of(phis->get(j)) - phi) < 1e-6) k = j;
      if (k == phis->size()) throw std::runtime_error("model: static.phi_deg has no node at " + p.name);
      const bool per_group = rows->size() == ngroups;
      for (std::size_t r = 0; r < rows->size(); ++r) {
        if (per_group && r != static_cast<std::size_t>(p.group)) continue;
        (*(*rows)[r].as_array())[k].as_floating_point()->get() = v;
      }
    } else {
      throw std::runtime_error("model: parameter '" + p.name + "' has no place in a lag model file");
    }
  }
  std::ostringstream os;
  os << t;
  return os.str();
}

double hopf_alpha_deg(const dynamics::RigSystem& system, double from_deg, double to_deg, int scan_points) {
  dynamics::Vector lambda = system.default_parameters();
  lambda[0] = from_deg * kRadPerDeg;
  dynamics::Vector guess = system.rest_state(0.0, lambda);
  double mu_prev = 0.0;
  bool have_prev = false;
  double a_prev = from_deg;
  dynamics::Vector guess_prev = guess;
  for (int i = 0; i <= scan_points; ++i) {
    const double a = from_deg + (to_deg - from_deg) * i / scan_points;
    double mu = 0.0;
    const bool ok = oscillatory_growth(system, a, guess, mu);
    if (ok && have_prev && mu_prev < 0.0 && mu >= 0.0) {
      double lo = a_prev, hi = a;
      dynamics::Vector g = guess_prev;
      for (int it = 0; it < 60 && hi - lo > 1e-10; ++it) {
        const double mid = 0.5 * (lo + hi);
        dynamics::Vector gm = g;
        double m = 0.0;
        if (!oscillatory_growth(system, mid, gm, m)) break;
        if (m < 0.0) {
          lo = mid;
          g = gm;
        } else {
          hi = mid;
        }
      }
      return 0.5 * (lo + hi);
    }
    have_prev = ok;
    mu_prev = mu;
    a_prev = a;
    guess_prev = guess;
  }
  return kNaN;
}

double cycle_amplitude_deg(const dynamics::RigSystem& system, double alpha_deg, double phi0_deg, double duration) {
  dynamics::Vector lambda = system.default_parameters();
  lambda[0] = alpha_deg * kRadPerDeg;
  const dynamics::Vector x0 = system.rest_state(phi0_deg * kRadPerDeg, lambda);
  dynamics::IntegratorOptions o;
  o.method = dynamics::IntegrationMethod::bdf;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-12;
  o.output_interval = 0.05;
  const auto traj = dynamics::integrate(system, x0, lambda, duration, o);
  dynamics::AttractorCriteria c;
  c.cycle_relative_change = 1e-6;
  const auto e = dynamics::classify_attractor(traj, c);
  if (e.kind != dynamics::AttractorKind::limit_cycle) return kNaN;
  return e.amplitude * kDegPerRad;
}

UncertaintyResult propagate_uncertainty(const std::string& text, const std::string& source, const UncertaintyOptions& o) {
  const FitCovariance cov = read_fit_covariance(text, source);
  const int n = static_cast<int>(cov.parameters.size());
  Eigen::VectorXd theta(n);
  for (int i = 0; i < n; ++i) theta[i] = cov.parameters[static_cast<std::size_t>(i)].value;
  // Perturbed sets: the Hopf search in a window around the nominal one (full range when it finds none),
  // the cycle released at the nominal amplitude (close to the cycle: a short run converges).
  double hopf0 = kNaN, amp0 = kNaN;
  auto evaluate = [&](const Eigen::VectorXd& th, bool amplitude) {
    auto sys = system_from_text(model_with_parameters(text, cov, th));
    double h = kNaN;
    if (std::isfinite(hopf0)) {
      const double w = 0.05 * (o.to_deg - o.from_deg);
      h = hopf_alpha_deg(*sys, std::max(o.from_deg, hopf0 - w), std::min(o.to_deg, hopf0 + w), 20);
    }
    if (!std::isfinite(h)) h = hopf_alpha_deg(*sys, o.from_deg, o.to_deg);
    double a = kNaN;
    if (amplitude) {
      a = std::isfinite(amp0) ? cycle_amplitude_deg(*sys, o.amplitude_alpha_deg, amp0, 40.0) : kNaN;
      if (!std::isfinite(a)) a = cycle_amplitude_deg(*sys, o.amplitude_alpha_deg);
    }
    return std::pair<double, double>(h, a);
  };
  UncertaintyResult r;
  for (const auto& p : cov.parameters) r.parameter_labels.push_back("alpha " + format_number(p.alpha_deg) + ": " + p.name);
  const auto nominal = evaluate(theta, std::isfinite(o.amplitude_alpha_deg));
  r.hopf_deg = hopf0 = nominal.first;
  r.amplitude_deg = amp0 = nominal.second;
  r.hopf_gradient.assign(static_cast<std::size_t>(n), 0.0);
  r.amplitude_gradient.assign(static_cast<std::size_t>(n), 0.0);
  const bool with_amplitude = std::isfinite(r.amplitude_deg);
  Eigen::VectorXd gh = Eigen::VectorXd::Zero(n), ga = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    const FitParameter& p = cov.parameters[static_cast<std::size_t>(i)];
    const double h = o.fd_relative_step * (std::isfinite(p.std) && p.std > 0 ? p.std : 1e-6 * (1.0 + std::abs(theta[i])));
    // Central where both sides are inside the search box, one-sided at a bound.
    Eigen::VectorXd up = theta, down = theta;
    up[i] = std::min(theta[i] + h, p.upper);
    down[i] = std::max(theta[i] - h, p.lower);
    const double span = up[i] - down[i];
    if (!(span > 0)) continue;  // a box of zero width: the parameter cannot move
    const auto fu = evaluate(up, with_amplitude), fd = evaluate(down, with_amplitude);
    gh[i] = (fu.first - fd.first) / span;
    ga[i] = with_amplitude ? (fu.second - fd.second) / span : 0.0;
    r.hopf_gradient[static_cast<std::size_t>(i)] = gh[i];
    r.amplitude_gradient[static_cast<std::size_t>(i)] = ga[i];
  }
  r.hopf_sigma_deg = std::isfinite(r.hopf_deg) ? std::sqrt(gh.dot(cov.sigma * gh)) : kNaN;
  r.amplitude_sigma_deg = with_amplitude ? std::sqrt(ga.dot(cov.sigma * ga)) : kNaN;
  if (o.monte_carlo > 0) {
    // Sigma = V D V^T (symmetric, possibly semi-definite): theta = theta_hat + V sqrt(max(D, 0)) z.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (cov.sigma + cov.sigma.transpose()));
    const Eigen::MatrixXd l = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<double> normal;
    for (int k = 0; k < o.monte_carlo; ++k) {
      Eigen::VectorXd z(n);
      for (int i = 0; i < n; ++i) z[i] = normal(rng);
      Eigen::VectorXd sample = theta + l * z;
      bool projected = false;
      for (int i = 0; i < n; ++i) {
        const FitParameter& p = cov.parameters[static_cast<std::size_t>(i)];
        const double v = std::clamp(sample[i], p.lower, p.upper);
        projected = projected || v != sample[i];
        sample[i] = v;
      }
      r.mc_projected += projected ? 1 : 0;
      const auto f = evaluate(sample, with_amplitude);
      r.mc_hopf.push_back(f.first);
      r.mc_amplitude.push_back(f.second);
    }
    auto stats = [](const std::vector<double>& v, double& mean, double& sd) {
      double s = 0, s2 = 0;
      int m = 0;
      for (double x : v)
        if (std::isfinite(x)) {
          s += x;
          ++m;
        }
      mean = m ? s / m : kNaN;
      for (double x : v)
        if (std::isfinite(x)) s2 += (x - mean) * (x - mean);
      sd = m > 1 ? std::sqrt(s2 / (m - 1)) : kNaN;
    };
    r.mc_samples = o.monte_carlo;
    stats(r.mc_hopf, r.mc_hopf_mean, r.mc_hopf_std);
    stats(r.mc_amplitude, r.mc_amplitude_mean, r.mc_amplitude_std);
  }
  return r;
}

}  // namespace wingrock::cli
