#include "wingrock/case_executor.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>

#include <toml++/toml.h>

#include "wingrock/command_context.hpp"
#include "wingrock/rom/model_file.hpp"

namespace wingrock::cli {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

datasets::Column column(const std::string& name, std::vector<double> values, const std::string& unit) {
  return datasets::Column{name, std::move(values), unit};
}

struct ModelExecutor {
  ModelExecutorOptions options;
  std::shared_ptr<const rom::ModelDefinition> model;

  rom::AeroCondition condition(double theta) const {
    return rom::AeroCondition{theta, model->rig.speed, model->rig.density, model->rig.span};
  }

  datasets::Record base_record(const CampaignCase& c) const {
    datasets::Record r;
    r.name = c.name;
    r.conditions.alpha = c.theta;
    r.conditions.speed = model->rig.speed;
    r.conditions.density = model->rig.density;
    r.conditions.span = model->rig.span;
    r.conditions.area = model->rig.area;
    r.conditions.inertia = model->rig.inertia;
    r.provenance.source = "model";
    r.provenance.citation = "evaluated by the model executor of wingrock campaign from " + options.model_file.string() +
                            " (noise " + std::to_string(options.noise_cl) + " Cl, seed " + std::to_string(options.seed) +
                            "): a planning study, not CFD";
    r.provenance.solver_version = std::string("wingrock ") + WINGROCK_VERSION + " model executor";
    r.provenance.case_toml = c.case_toml;
    return r;
  }

  std::vector<datasets::Record> operator()(const CampaignCase& c, const std::filesystem::path&, bool) const {
    const rom::RollModel& m = *model->model;
    const Eigen::VectorXd parameter_vector = m.default_parameters();
    const std::span<const double> params(parameter_vector.data(), static_cast<std::size_t>(parameter_vector.size()));
    const int nx = m.num_internal_states();
    rom::ModelEvaluation e;
    e.resize(nx, static_cast<int>(parameter_vector.size()));
    std::mt19937_64 rng(options.seed ^ fnv1a(c.name));
    std::normal_distribution<double> normal(0.0, 1.0);
    auto noise = [&] { return options.noise_cl > 0.0 ? options.noise_cl * normal(rng) : 0.0; };
    const rom::AeroCondition cond = condition(c.theta);
    std::vector<double> x(static_cast<std::size_t>(nx), 0.0);
    auto cl_at = [&](double phi, double p, const std::vector<double>& internal) {
      m.evaluate(cond, rom::MotionState{phi, p, internal}, params, false, e);
      return e.cl;
    };

    datasets::Record r = base_record(c);
    if (c.kind == "static") {
      m.steady_internal_state(cond, c.phi, params, x);
      r.kind = datasets::RecordKind::static_points;
      r.columns = {column("phi", {c.phi}, "rad"), column("Cl", {cl_at(c.phi, 0.0, x) + noise()}, "1")};
      return {r};
    }
    if (c.kind != "forced")
      throw std::runtime_error("case " + c.name + ": the model executor runs static and forced cases, not " + c.kind);

    toml::table t;
    try {
      t = toml::parse(c.case_toml, c.name);
    } catch (const toml::parse_error& err) {
      throw std::runtime_error("case " + c.name + ": " + std::string(err.description()));
    }
    const toml::table* law = nullptr;
    if (const toml::table* motion = t["motion"].as_table())
      for (const auto& [name, node] : *motion)
        if (const toml::table* n = node.as_table(); n && (*n)["law"].value_or(std::string()) == "fourier") law = n;
    if (!law) throw std::runtime_error("case " + c.name + ": no [motion.<node>] with law = \"fourier\"");
    const double phi0 = (*law)["mean_deg"].value_or(0.0) * kDeg;
    const double amplitude = (*law)["amplitude_deg"].value_or(0.0) * kDeg;
    const double f = (*law)["frequency_Hz"].value_or(0.0);
    const auto steps = t["time"]["steps"].value_or(std::int64_t{0});
    const auto per_period = t["time"]["steps_per_period"].value_or(std::int64_t{0});
    if (!(amplitude > 0.0) || !(f > 0.0) || steps < 4 || per_period < 1)
      throw std::runtime_error("case " + c.name + ": expected amplitude_deg > 0, frequency_Hz > 0, time.steps >= 4 and "
                               "time.steps_per_period >= 1");
    const double w = 2.0 * std::numbers::pi * f;
    const double dt = 1.0 / (f * static_cast<double>(per_period));
    const double h = dt / options.substeps;
    auto phi_of = [&](double time) { return phi0 + amplitude * std::sin(w * time); };
    auto p_of = [&](double time) { return amplitude * w * std::cos(w * time); };
    auto rate = [&](double time, const std::vector<double>& state) {
      m.evaluate(cond, rom::MotionState{phi_of(time), p_of(time), state}, params, false, e);
      return std::vector<double>(e.internal_rate.data(), e.internal_rate.data() + nx);
    };
    m.steady_internal_state(cond, phi_of(0.0), params, x);
    std::vector<double> tc, phic, pc, clc;
    for (std::int64_t k = 0; k < steps; ++k) {
      const double time = static_cast<double>(k) * dt;
      if (k > 0)
        for (int s = 0; s < options.substeps; ++s) {
          const double t0 = static_cast<double>(k - 1) * dt + s * h;
          auto axpy = [&](const std::vector<double>& a, double scale) {
            std::vector<double> y = x;
            for (int i = 0; i < nx; ++i) y[static_cast<std::size_t>(i)] += scale * a[static_cast<std::size_t>(i)];
            return y;
          };
          const auto k1 = rate(t0, x);
          const auto k2 = rate(t0 + 0.5 * h, axpy(k1, 0.5 * h));
          const auto k3 = rate(t0 + 0.5 * h, axpy(k2, 0.5 * h));
          const auto k4 = rate(t0 + h, axpy(k3, h));
          for (int i = 0; i < nx; ++i) {
            const auto j = static_cast<std::size_t>(i);
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
          }
        }
      tc.push_back(time);
      phic.push_back(phi_of(time));
      pc.push_back(p_of(time));
      clc.push_back(cl_at(phic.back(), pc.back(), x) + noise());
    }
    r.kind = datasets::RecordKind::forced;
    r.forced = datasets::ForcedMotion{phi0, amplitude, f};
    r.columns = {column("t", tc, "s"), column("phi", phic, "rad"), column("p", pc, "rad/s"), column("Cl", clc, "1")};
    return {r};
  }
};

}  // namespace

std::string ModelExecutorOptions::validate() const {
  if (model_file.empty()) return "adaptive.model: the model executor needs a model file";
  if (!(noise_cl >= 0.0) || !std::isfinite(noise_cl)) return "adaptive.model_noise_cl: expected a finite value >= 0";
  if (substeps < 1) return "substeps: expected >= 1";
  return {};
}

CaseRunner model_case_runner(const ModelExecutorOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) throw UsageError(problem);
  ModelExecutor ex;
  ex.options = options;
  try {
    ex.model = std::make_shared<const rom::ModelDefinition>(rom::load_model_file(options.model_file));
  } catch (const rom::ModelFileError& e) {
    throw UsageError(std::string("adaptive.model: ") + e.what());
  }
  return ex;
}

}  // namespace wingrock::cli
