#include "wingrock/simulate_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "wingrock/datasets/result_writer.hpp"
#include "wingrock/dynamics/time_integration.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/plotting.hpp"
#include "wingrock/progress.hpp"
#include "wingrock/provenance.hpp"

namespace wingrock::cli {

using nlohmann::json;

CLI::App* add_simulate_command(CLI::App& app, SimulateSettings& s) {
  CLI::App* cmd = app.add_subcommand("simulate", "Release the rig from (phi0, p0) and classify the attractor reached");
  cmd->add_option("MODEL", s.model, "model file (TOML)")->required();
  cmd->add_option("--alpha", s.alpha_deg, "sting pitch angle alpha, deg")->required();
  cmd->add_option("--phi0", s.phi0_deg, "initial roll angle, deg")->required();
  cmd->add_option("--p0", s.p0_deg_s, "initial roll rate, deg/s")->capture_default_str();
  cmd->add_option("--duration", s.duration, "simulated time, s (> 0)")->required();
  cmd->add_option("--sample-interval", s.sample_interval, "time between stored samples, s (0 = duration/5000)")
      ->capture_default_str();
  s.integrator.add_options(*cmd);
  cmd->add_option("--settle-amplitude", s.equilibrium_amplitude_deg,
                  "amplitude below which the motion counts as settled (equilibrium), deg")
      ->capture_default_str();
  cmd->add_option("--cycle-tolerance", s.cycle_relative_change,
                  "relative change of successive peak amplitudes that counts as a limit cycle")
      ->capture_default_str();
  cmd->add_option("--out", s.out, "folder for results.h5, summary.json, time_history.csv and plots");
  cmd->add_option("--json", s.json, "write the JSON summary to this file");
  cmd->add_flag("!--no-plots", s.plots, "do not run the plot scripts");
  return cmd;
}

namespace {

struct Oscillation {
  double frequency_hz = 0.0;
  std::string source = "none";  // "limit_cycle" | "decaying_oscillation" | "none"
};

// Frequency of a decaying oscillation from its peak times: successive maxima of a linear damped
// oscillator are exactly one damped period apart. Peaks within `noise` of the final value are ignored.
double peak_frequency(const dynamics::Trajectory& trajectory, double final_value, double noise) {
  std::vector<double> times;
  for (std::size_t i = 0; i < trajectory.peak_times.size(); ++i)
    if (trajectory.peak_values[i] - final_value > noise) times.push_back(trajectory.peak_times[i]);
  if (times.size() < 2) return 0.0;
  return static_cast<double>(times.size() - 1) / (times.back() - times.front());
}

std::string describe(const dynamics::AttractorEstimate& a, const Oscillation& o) {
  char line[256];
  if (a.kind == dynamics::AttractorKind::limit_cycle) {
    std::snprintf(line, sizeof line, "limit cycle   amplitude = %.4f deg   max |phi| = %.4f deg   frequency = %.5g Hz   period = %.5g s",
                  a.amplitude * kDegPerRad, a.max_abs * kDegPerRad, a.frequency, a.frequency > 0 ? 1 / a.frequency : 0.0);
  } else if (a.kind == dynamics::AttractorKind::equilibrium) {
    std::snprintf(line, sizeof line, "equilibrium   phi = %.4f deg%s", a.final_value * kDegPerRad,
                  o.frequency_hz > 0 ? ("   (decaying oscillation, " + std::to_string(o.frequency_hz) + " Hz)").c_str() : "");
  } else {
    std::snprintf(line, sizeof line, "other (not settled, no steady cycle)   last amplitude = %.4f deg   final phi = %.4f deg",
                  a.amplitude * kDegPerRad, a.final_value * kDegPerRad);
  }
  return line;
}

}  // namespace

int run_simulate(const SimulateSettings& s, const CommandContext& context) {
  // Check everything the user gave before computing anything.
  require_finite(s.alpha_deg, "--alpha");
  require_finite(s.phi0_deg, "--phi0");
  require_finite(s.p0_deg_s, "--p0");
  require_finite(s.duration, "--duration", true);
  require_finite(s.sample_interval, "--sample-interval");
  if (s.sample_interval < 0) throw UsageError("--sample-interval: expected a value >= 0");
  require_finite(s.equilibrium_amplitude_deg, "--settle-amplitude", true);
  require_finite(s.cycle_relative_change, "--cycle-tolerance", true);
  dynamics::IntegratorOptions integrator = s.integrator.resolve();
  integrator.output_interval = s.sample_interval > 0 ? s.sample_interval : s.duration / 5000.0;
  if (!s.json.empty()) check_output_file(s.json, "--json");
  if (!s.out.empty()) check_output_folder(s.out, "--out");
  LoadedModel model = load_rig_model(s.model);
  const dynamics::RigSystem& system = *model.system;

  Progress progress(context.err, context.quiet, "simulate");
  dynamics::Vector lambda = system.default_parameters();
  lambda[dynamics::RigSystem::kAlpha] = s.alpha_deg * kRadPerDeg;
  dynamics::Vector x0 = system.rest_state(s.phi0_deg * kRadPerDeg, lambda);
  x0[1] = s.p0_deg_s * kRadPerDeg;
  progress.message("integrating " + format_number(s.duration) + " s (" + s.integrator.method + ")");
  const auto integration_start = std::chrono::steady_clock::now();
  const dynamics::Trajectory trajectory = dynamics::integrate(system, x0, lambda, s.duration, integrator);
  const double integration_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - integration_start).count();
  if (!trajectory.completed)
    throw std::runtime_error("integration stopped before t = " + std::to_string(s.duration) + " s: " + trajectory.message);
  dynamics::AttractorCriteria criteria;
  criteria.equilibrium_amplitude = s.equilibrium_amplitude_deg * kRadPerDeg;
  criteria.cycle_relative_change = s.cycle_relative_change;
  const dynamics::AttractorEstimate attractor = dynamics::classify_attractor(trajectory, criteria);
  progress.message(std::to_string(trajectory.times.size()) + " samples, " + std::to_string(trajectory.peak_times.size()) +
                   " peaks");

  Oscillation oscillation;
  if (attractor.kind == dynamics::AttractorKind::limit_cycle) {
    oscillation = {attractor.frequency, "limit_cycle"};
  } else {
    // Peaks near the integrator's absolute tolerance are timed poorly: keep those well above it.
    const double noise = std::max(1e-3 * criteria.equilibrium_amplitude, 1e4 * integrator.absolute_tolerance);
    const double f = peak_frequency(trajectory, attractor.final_value, noise);
    if (f > 0) oscillation = {f, "decaying_oscillation"};
    else if (attractor.frequency > 0) oscillation = {attractor.frequency, "peaks"};
  }

  json summary;
  summary["attractor"] = dynamics::to_string(attractor.kind);
  summary["amplitude_deg"] = attractor.amplitude * kDegPerRad;
  summary["frequency_hz"] = oscillation.frequency_hz;
  summary["final_phi_deg"] = attractor.final_value * kDegPerRad;
  summary["frequency_source"] = oscillation.source;
  summary["max_phi_deg"] = attractor.max_abs * kDegPerRad;
  summary["mean_phi_deg"] = attractor.mean * kDegPerRad;
  summary["period_s"] = oscillation.frequency_hz > 0 ? json(1.0 / oscillation.frequency_hz) : json(nullptr);
  summary["alpha_deg"] = s.alpha_deg;
  summary["phi0_deg"] = s.phi0_deg;
  summary["p0_deg_s"] = s.p0_deg_s;
  summary["duration_s"] = s.duration;
  summary["method"] = s.integrator.method;
  summary["peaks"] = trajectory.peak_times.size();
  summary["integration_s"] = integration_s;  // wall time of the time integration alone (the ROM's cost)
  add_provenance(summary, "simulate", context, model);
  const std::string summary_text = dump_json(summary);

  if (!s.out.empty()) {
    OutputStage stage(s.out);
    const std::size_t n = trajectory.times.size();
    const int dim = system.dimension();
    std::vector<double> phi(n), p(n), cl(n), states(n * static_cast<std::size_t>(dim));
    std::ostringstream csv;
    csv.precision(12);
    csv << "time_s,phi_deg,p_deg_s,cl\n";
    for (std::size_t i = 0; i < n; ++i) {
      const dynamics::Vector& x = trajectory.states[i];
      phi[i] = x[0] * kDegPerRad;
      p[i] = x[1] * kDegPerRad;
      cl[i] = system.rolling_moment_coefficient(x, lambda);
      for (int k = 0; k < dim; ++k) states[i * dim + k] = x[k];
      csv << trajectory.times[i] << ',' << phi[i] << ',' << p[i] << ',' << cl[i] << '\n';
    }
    {
      datasets::ResultWriter writer(stage.file("results.h5"));
      auto& file = writer.file();
      write_provenance(file, "simulate", context, model);
      file.write_attribute("/", "summary_json", summary_text);
      file.write("/time_history/time_s", trajectory.times);
      file.write("/time_history/phi_deg", phi);
      file.write("/time_history/p_deg_s", p);
      file.write("/time_history/cl", cl);
      file.write("/time_history/state", states, n, static_cast<std::size_t>(dim));
      std::string names;
      for (const auto& name : system.state_names()) names += (names.empty() ? "" : ",") + name;
      file.write_attribute("/time_history/state", "columns", names);
      file.write_attribute("/time_history/state", "units", std::string("SI: rad, rad/s, model internal states"));
      std::vector<double> peak_deg, trough_deg;
      for (double v : trajectory.peak_values) peak_deg.push_back(v * kDegPerRad);
      for (double v : trajectory.trough_values) trough_deg.push_back(v * kDegPerRad);
      file.write("/peaks/time_s", trajectory.peak_times);
      file.write("/peaks/phi_deg", peak_deg);
      file.write("/troughs/time_s", trajectory.trough_times);
      file.write("/troughs/phi_deg", trough_deg);
      file.write_attribute("/attractor", "kind", dynamics::to_string(attractor.kind));
      file.write_attribute("/attractor", "amplitude_deg", attractor.amplitude * kDegPerRad);
      file.write_attribute("/attractor", "frequency_hz", oscillation.frequency_hz);
      file.write_attribute("/attractor", "final_phi_deg", attractor.final_value * kDegPerRad);
      file.write_attribute("/attractor", "max_phi_deg", attractor.max_abs * kDegPerRad);
      file.write_attribute("/attractor", "mean_phi_deg", attractor.mean * kDegPerRad);
      writer.commit();
    }
    write_text_atomically(stage.file("summary.json"), summary_text);
    write_text_atomically(stage.file("time_history.csv"), csv.str());
    if (s.plots)
      run_plot_script("time_history.py", {stage.file("time_history.csv").string(), stage.file("summary.json").string(),
                                          stage.staging().string()},
                      context.err);
    stage.commit();
  }
  if (!s.json.empty()) write_text_atomically(s.json, summary_text);

  context.out << "wingrock simulate: " << model.source << "  alpha = " << s.alpha_deg << " deg  phi0 = " << s.phi0_deg
              << " deg  p0 = " << s.p0_deg_s << " deg/s  " << s.duration << " s\n";
  context.out << "  attractor: " << describe(attractor, oscillation) << "\n";
  if (!s.out.empty()) context.out << "  results in " << s.out << "\n";
  return 0;
}

}  // namespace wingrock::cli
