#include "wingrock/identification/synthetic_records.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "wingrock/dynamics/rig_system.hpp"
#include "wingrock/dynamics/time_integration.hpp"

namespace wingrock::identification {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

std::string broken(const char* key, double value, const char* constraint) {
  return std::string(key) + " must be " + constraint + ", got " + number(value);
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

Eigen::VectorXd model_parameters(const rom::RollModel& model, const Eigen::VectorXd& parameters) {
  if (parameters.size() == 0) return model.default_parameters();
  const auto expected = static_cast<Eigen::Index>(model.parameter_names().size());
  if (parameters.size() != expected)
    throw std::invalid_argument("synthetic record: " + std::to_string(parameters.size()) +
                                " parameters given, the model has " + std::to_string(expected));
  return parameters;
}

void check(const std::string& problem, const char* what) {
  if (!problem.empty()) throw std::invalid_argument(std::string(what) + ": " + problem);
}

rom::AeroCondition condition_of(const rom::RigParameters& rig, double alpha) {
  return {alpha, rig.speed, rig.density, rig.span};
}

datasets::RecordConditions conditions_of(const rom::RigParameters& rig, double alpha) {
  datasets::RecordConditions c;
  c.alpha = alpha;
  c.speed = rig.speed;
  c.density = rig.density;
  c.span = rig.span;
  c.area = rig.area;
  c.inertia = rig.inertia;
  return c;
}

// Adds the noise to `cl` in place; the generator is seeded with the seed and the record name.
void add_noise(std::vector<double>& cl, const SyntheticNoise& noise, const std::string& name) {
  if (cl.empty() || (noise.noise_std == 0.0 && noise.noise_fraction == 0.0)) return;
  const auto [lo, hi] = std::minmax_element(cl.begin(), cl.end());
  const double sigma = noise.noise_std + noise.noise_fraction * (*hi - *lo);
  if (sigma == 0.0) return;
  const std::uint64_t h = fnv1a(name);
  std::seed_seq seq{noise.seed, static_cast<unsigned>(h & 0xffffffffu), static_cast<unsigned>(h >> 32)};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> normal(0.0, sigma);
  for (double& value : cl) value += normal(rng);
}

std::size_t sample_count(double duration, double interval) {
  return static_cast<std::size_t>(std::floor(duration / interval * (1.0 + 1e-12))) + 1;
}

datasets::Column column(const char* name, std::vector<double> values, const char* unit) {
  return datasets::Column{name, std::move(values), unit};
}

}  // namespace

std::string SyntheticNoise::validate() const {
  if (!(noise_std >= 0.0) || !std::isfinite(noise_std)) return broken("noise_std", noise_std, "finite and >= 0");
  if (!(noise_fraction >= 0.0) || !std::isfinite(noise_fraction))
    return broken("noise_fraction", noise_fraction, "finite and >= 0");
  return {};
}

std::string ForcedRecordSpec::validate() const {
  if (!std::isfinite(alpha)) return broken("alpha", alpha, "finite");
  if (!std::isfinite(phi0)) return broken("phi0", phi0, "finite");
  if (!(amplitude > 0.0) || !std::isfinite(amplitude)) return broken("amplitude", amplitude, "finite and > 0");
  if (!(frequency > 0.0) || !std::isfinite(frequency)) return broken("frequency", frequency, "finite and > 0");
  if (!(duration > 0.0) || !std::isfinite(duration)) return broken("duration", duration, "finite and > 0");
  if (!(sample_interval > 0.0 && sample_interval <= duration))
    return broken("sample_interval", sample_interval, "> 0 and <= duration");
  if (!(settle_periods >= 0.0) || !std::isfinite(settle_periods))
    return broken("settle_periods", settle_periods, "finite and >= 0");
  if (substeps_per_sample < 1) return broken("substeps_per_sample", substeps_per_sample, ">= 1");
  if (!(max_substep > 0.0)) return broken("max_substep", max_substep, "> 0");
  return {};
}

std::string FreeRecordSpec::validate() const {
  if (!std::isfinite(alpha)) return broken("alpha", alpha, "finite");
  if (!std::isfinite(phi0)) return broken("phi0", phi0, "finite");
  if (!std::isfinite(p0)) return broken("p0", p0, "finite");
  if (!(duration > 0.0) || !std::isfinite(duration)) return broken("duration", duration, "finite and > 0");
  if (!(sample_interval > 0.0 && sample_interval <= duration))
    return broken("sample_interval", sample_interval, "> 0 and <= duration");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0))
    return broken("relative_tolerance", relative_tolerance, "in (0, 1)");
  if (!(absolute_tolerance > 0.0)) return broken("absolute_tolerance", absolute_tolerance, "> 0");
  return {};
}

datasets::Record synthesize_forced_record(const rom::RollModel& model, const rom::RigParameters& rig,
                                          const ForcedRecordSpec& spec, const SyntheticNoise& noise,
                                          const Eigen::VectorXd& parameters) {
  check(spec.validate(), "forced record");
  check(rig.validate(), "rig");
  check(noise.validate(), "noise");
  const Eigen::VectorXd theta = model_parameters(model, parameters);
  const std::span<const double> params(theta.data(), static_cast<std::size_t>(theta.size()));
  const rom::AeroCondition condition = condition_of(rig, spec.alpha);
  const int nx = model.num_internal_states();
  const int np = static_cast<int>(theta.size());

  const double omega = 2.0 * kPi * spec.frequency;
  auto phi_of = [&](double t) { return spec.phi0 + spec.amplitude * std::sin(omega * t); };
  auto p_of = [&](double t) { return spec.amplitude * omega * std::cos(omega * t); };

  rom::ModelEvaluation eval;
  eval.resize(nx, np);
  Eigen::VectorXd x(nx), k1(nx), k2(nx), k3(nx), k4(nx), xs(nx);
  auto rate = [&](double t, const Eigen::VectorXd& state, Eigen::VectorXd& out) {
    rom::MotionState m{phi_of(t), p_of(t), std::span<const double>(state.data(), static_cast<std::size_t>(nx))};
    model.evaluate(condition, m, params, false, eval);
    out = eval.internal_rate;
  };
  auto rk4_step = [&](double t, double h) {
    rate(t, x, k1);
    xs = x + 0.5 * h * k1;
    rate(t + 0.5 * h, xs, k2);
    xs = x + 0.5 * h * k2;
    rate(t + 0.5 * h, xs, k3);
    xs = x + h * k3;
    rate(t + h, xs, k4);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  };
  // Integrates x from t0 to t1 in equal substeps no longer than h_max.
  auto advance = [&](double t0, double t1, int min_steps) {
    if (t1 <= t0) return;
    const int steps = std::max(min_steps, static_cast<int>(std::ceil((t1 - t0) / spec.max_substep)));
    const double h = (t1 - t0) / steps;
    for (int i = 0; i < steps; ++i) rk4_step(t0 + i * h, h);
  };

  const double t_start = -spec.settle_periods / spec.frequency;
  if (nx > 0) model.steady_internal_state(condition, phi_of(t_start), params, std::span<double>(x.data(), nx));
  advance(t_start, 0.0, 1);

  const std::size_t n = sample_count(spec.duration, spec.sample_interval);
  std::vector<double> t(n), phi(n), p(n), cl(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = static_cast<double>(k) * spec.sample_interval;
    if (k > 0) advance(t[k - 1], t[k], spec.substeps_per_sample);
    phi[k] = phi_of(t[k]);
    p[k] = p_of(t[k]);
    rom::MotionState m{phi[k], p[k], std::span<const double>(x.data(), static_cast<std::size_t>(nx))};
    model.evaluate(condition, m, params, false, eval);
    cl[k] = eval.cl;
  }

  datasets::Record record;
  record.name = spec.name.empty() ? "forced_a" + number(spec.alpha * kDegPerRad) + "_f" + number(spec.frequency) +
                                        "_A" + number(spec.amplitude * kDegPerRad)
                                  : spec.name;
  add_noise(cl, noise, record.name);
  record.kind = datasets::RecordKind::forced;
  record.conditions = conditions_of(rig, spec.alpha);
  record.forced = datasets::ForcedMotion{spec.phi0, spec.amplitude, spec.frequency};
  record.columns.push_back(column("t", std::move(t), "s"));
  record.columns.push_back(column("phi", std::move(phi), "rad"));
  if (spec.include_p) record.columns.push_back(column("p", std::move(p), "rad/s"));
  record.columns.push_back(column("Cl", std::move(cl), "1"));
  record.provenance.source = "synthetic";
  record.provenance.citation = "RK4 forced-motion integration of a " + std::string(model.kind()) + " model";
  return record;
}

datasets::Record synthesize_free_record(const rom::RollModel& model, const rom::RigParameters& rig,
                                        const FreeRecordSpec& spec, const SyntheticNoise& noise,
                                        const Eigen::VectorXd& parameters) {
  check(spec.validate(), "free record");
  check(rig.validate(), "rig");
  check(noise.validate(), "noise");
  const Eigen::VectorXd theta = model_parameters(model, parameters);
  const dynamics::RigSystem system(rig, model.clone(), spec.alpha);
  dynamics::Vector lambda = system.default_parameters();
  lambda.tail(theta.size()) = theta;
  dynamics::Vector x0 = system.rest_state(spec.phi0, lambda);
  x0[1] = spec.p0;

  dynamics::IntegratorOptions options;
  options.relative_tolerance = spec.relative_tolerance;
  options.absolute_tolerance = spec.absolute_tolerance;
  const std::size_t n = sample_count(spec.duration, spec.sample_interval);
  const double t_end = static_cast<double>(n - 1) * spec.sample_interval;
  options.output_interval = spec.sample_interval;
  const dynamics::Trajectory trajectory = dynamics::integrate(system, x0, lambda, t_end, options);
  if (!trajectory.completed) throw std::runtime_error("free record: CVODE failed: " + trajectory.message);

  const std::size_t m = trajectory.times.size();
  std::vector<double> t(m), phi(m), p(m), cl(m);
  for (std::size_t k = 0; k < m; ++k) {
    t[k] = trajectory.times[k];
    phi[k] = trajectory.states[k][0];
    p[k] = trajectory.states[k][1];
    cl[k] = system.rolling_moment_coefficient(trajectory.states[k], lambda);
  }
  datasets::Record record;
  record.name = spec.name.empty() ? "free_a" + number(spec.alpha * kDegPerRad) + "_phi" + number(spec.phi0 * kDegPerRad)
                                  : spec.name;
  add_noise(cl, noise, record.name);
  record.kind = datasets::RecordKind::free;
  record.conditions = conditions_of(rig, spec.alpha);
  record.columns.push_back(column("t", std::move(t), "s"));
  record.columns.push_back(column("phi", std::move(phi), "rad"));
  if (spec.include_p) record.columns.push_back(column("p", std::move(p), "rad/s"));
  record.columns.push_back(column("Cl", std::move(cl), "1"));
  record.provenance.source = "synthetic";
  record.provenance.citation = "CVODE free-to-roll integration of a " + std::string(model.kind()) + " model";
  return record;
}

datasets::Record synthesize_static_record(const rom::RollModel& model, const rom::RigParameters& rig, double alpha,
                                          const std::vector<double>& phi, const SyntheticNoise& noise,
                                          const std::string& name, const Eigen::VectorXd& parameters) {
  check(rig.validate(), "rig");
  check(noise.validate(), "noise");
  if (phi.empty()) throw std::invalid_argument("static record: no roll angles given");
  const Eigen::VectorXd theta = model_parameters(model, parameters);
  const std::span<const double> params(theta.data(), static_cast<std::size_t>(theta.size()));
  const rom::AeroCondition condition = condition_of(rig, alpha);
  const int nx = model.num_internal_states();
  rom::ModelEvaluation eval;
  eval.resize(nx, static_cast<int>(theta.size()));
  Eigen::VectorXd x(nx);
  std::vector<double> cl(phi.size());
  for (std::size_t i = 0; i < phi.size(); ++i) {
    if (!std::isfinite(phi[i])) throw std::invalid_argument("static record: non-finite roll angle at index " +
                                                            std::to_string(i));
    if (nx > 0) model.steady_internal_state(condition, phi[i], params, std::span<double>(x.data(), nx));
    rom::MotionState m{phi[i], 0.0, std::span<const double>(x.data(), static_cast<std::size_t>(nx))};
    model.evaluate(condition, m, params, false, eval);
    cl[i] = eval.cl;
  }
  datasets::Record record;
  record.name = name.empty() ? "static_a" + number(alpha * kDegPerRad) : name;
  add_noise(cl, noise, record.name);
  record.kind = datasets::RecordKind::static_points;
  record.conditions = conditions_of(rig, alpha);
  record.columns.push_back(column("phi", phi, "rad"));
  record.columns.push_back(column("Cl", std::move(cl), "1"));
  record.provenance.source = "synthetic";
  record.provenance.citation = "steady state of a " + std::string(model.kind()) + " model";
  return record;
}

}  // namespace wingrock::identification
