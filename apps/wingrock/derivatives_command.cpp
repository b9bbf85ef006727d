#include "wingrock/derivatives_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "wingrock/datasets/campaign.hpp"
#include "wingrock/identification/fourier_analysis.hpp"
#include "wingrock/identification/rotary_slope.hpp"
#include "wingrock/identification/static_curve.hpp"
#include "wingrock/model_setup.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/plotting.hpp"
#include "wingrock/progress.hpp"
#include "wingrock/provenance.hpp"

namespace wingrock::cli {

using nlohmann::json;
namespace id = identification;

CLI::App* add_derivatives_command(CLI::App& app, DerivativesSettings& s) {
  CLI::App* cmd = app.add_subcommand(
      "derivatives",
      "Forced-oscillation roll derivatives (Fourier, seed 002 eq. 9), static-curve equilibria and the pitchfork, "
      "rotary slopes of a campaign");
  cmd->add_option("CAMPAIGN", s.campaign, "campaign store (HDF5, docs/campaign-format.md)")->required();
  cmd->add_option("--json", s.json, "write the results (JSON) to this file");
  cmd->add_option("--out", s.out, "folder for derivatives.json, CSV tables and plots");
  cmd->add_option("--harmonics", s.harmonics, "harmonics fitted besides the mean (>= 1)")->capture_default_str();
  cmd->add_option("--transient-periods", s.transient_periods,
                  "whole periods dropped at the start of each forced record; < 0 = automatic periodicity check")
      ->capture_default_str();
  cmd->add_option("--errors", s.errors,
                  "standard errors of the Fourier coefficients: newey_west (autocorrelation-consistent) or white")
      ->capture_default_str();
  cmd->add_option("--static-degree", s.static_degree,
                  "polynomial degree of the static curves; < 0 = selected by BIC up to 7")
      ->capture_default_str();
  cmd->add_flag("--static-odd", s.static_odd, "static curves odd in phi (only odd powers)");
  cmd->add_flag("!--no-plots", s.plots, "do not run the plot scripts");
  return cmd;
}

namespace {

constexpr double kPi = std::numbers::pi;

struct ForcedResult {
  const datasets::Record* record = nullptr;
  id::ForcedOscillation motion;
  id::ForcedDerivatives derivatives;
};

struct StaticGroup {
  double alpha = 0.0;
  std::vector<std::string> records;
  std::vector<double> phi, cl;
  id::StaticCurveFit fit;
};

struct RotaryResult {
  const datasets::Record* record = nullptr;
  std::vector<double> omega_hat;
  id::RotarySlope slope;
};

std::string record_context(const DerivativesSettings& s, const datasets::Record& r) {
  return s.campaign + ": record '" + r.name + "'";
}

void estimate_pair(json& j, const std::string& key, const id::Estimate& e, double scale = 1.0) {
  j[key] = e.value * scale;
  j[key + "_std"] = e.std * std::abs(scale);
}

json equilibrium_json(const id::Equilibrium& e) {
  return {{"phi_deg", e.phi.value * kDegPerRad},
          {"phi_std_deg", e.phi.std * kDegPerRad},
          {"slope", e.slope.value},
          {"slope_std", e.slope.std},
          {"stable", e.stable}};
}

std::string pm(const id::Estimate& e, double scale = 1.0) {
  char text[96];
  std::snprintf(text, sizeof text, "%10.5g +- %-9.3g", e.value * scale, e.std * std::abs(scale));
  return text;
}

ForcedResult analyse_forced(const DerivativesSettings& s, const datasets::Record& r,
                            const id::ForcedAnalysisOptions& options) {
  ForcedResult out;
  out.record = &r;
  out.motion.alpha = r.conditions.alpha;
  out.motion.phi0 = r.forced->phi0;
  out.motion.amplitude = r.forced->amplitude;
  out.motion.frequency = r.forced->frequency;
  out.motion.speed = r.conditions.speed;
  out.motion.span = r.conditions.span;
  try {
    out.derivatives = id::forced_oscillation_derivatives(r.column("t"), r.column("Cl"), out.motion, options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(record_context(s, r) + ": " + e.what());
  }
  return out;
}

json forced_json(const ForcedResult& f) {
  const datasets::Record& r = *f.record;
  const id::ForcedDerivatives& d = f.derivatives;
  json j;
  j["name"] = r.name;
  j["alpha_deg"] = r.conditions.alpha * kDegPerRad;
  j["frequency_hz"] = f.motion.frequency;
  j["amplitude_deg"] = f.motion.amplitude * kDegPerRad;
  j["phi0_deg"] = f.motion.phi0 * kDegPerRad;
  estimate_pair(j, "Cl_beta", d.cl_beta);
  estimate_pair(j, "Clp_eff", d.clp_eff);
  estimate_pair(j, "Cl_beta_sin_alpha", d.cl_beta_sin_alpha);
  estimate_pair(j, "Cl0", d.fit.mean);
  estimate_pair(j, "Cls", d.cls);
  estimate_pair(j, "Clc", d.clc);
  j["reduced_frequency"] = kPi * f.motion.frequency * f.motion.span / f.motion.speed;
  j["rotation_sense"] = id::to_string(d.sense);
  j["cycle_work"] = d.cycle_work;
  j["periods_dropped"] = d.transient.periods_dropped;
  j["periods_used"] = d.fit.periods;
  j["periodic"] = d.transient.periodic;
  j["samples_used"] = d.fit.samples;
  j["residual_rms"] = d.fit.residual_rms;
  j["harmonics"] = d.fit.harmonics;
  j["errors"] = id::to_string(d.fit.residual_model);
  json higher = json::array();
  for (int k = 2; k <= d.fit.harmonics; ++k)
    higher.push_back({{"k", k},
                      {"sine", d.fit.sine[k - 1].value},
                      {"sine_std", d.fit.sine[k - 1].std},
                      {"cosine", d.fit.cosine[k - 1].value},
                      {"cosine_std", d.fit.cosine[k - 1].std}});
  j["higher_harmonics"] = higher;
  return j;
}

json static_json(const StaticGroup& g) {
  json j;
  j["alpha_deg"] = g.alpha * kDegPerRad;
  j["records"] = g.records;
  j["points"] = g.phi.size();
  j["degree"] = g.fit.degree;
  j["odd"] = g.fit.odd;
  j["residual_rms"] = g.fit.residual_rms;
  j["phi_min_deg"] = g.fit.phi_min * kDegPerRad;
  j["phi_max_deg"] = g.fit.phi_max * kDegPerRad;
  estimate_pair(j, "slope_at_zero", g.fit.slope_at_zero);
  const double sin_alpha = std::sin(g.alpha);
  estimate_pair(j, "Cl_beta_at_zero", sin_alpha != 0.0 ? g.fit.slope_at_zero : id::Estimate{},
                sin_alpha != 0.0 ? 1.0 / sin_alpha : 1.0);
  json eq = json::array();
  for (const auto& e : g.fit.equilibria) eq.push_back(equilibrium_json(e));
  j["equilibria"] = eq;
  return j;
}

json rotary_json(const RotaryResult& r) {
  json j;
  j["name"] = r.record->name;
  j["alpha_deg"] = r.record->conditions.alpha * kDegPerRad;
  estimate_pair(j, "Cl_Omega", r.slope.slope);
  estimate_pair(j, "Cl0", r.slope.intercept);
  j["samples"] = r.slope.samples;
  j["residual_rms"] = r.slope.residual_rms;
  j["omega_hat_min"] = r.slope.omega_hat_min;
  j["omega_hat_max"] = r.slope.omega_hat_max;
  j["propelling"] = r.slope.propelling();
  return j;
}

std::string table(const std::vector<ForcedResult>& forced, const std::vector<StaticGroup>& statics,
                  const std::optional<id::Pitchfork>& pitchfork, const std::vector<RotaryResult>& rotary,
                  const std::string& errors) {
  std::ostringstream out;
  char line[512];
  std::size_t width = 6;
  for (const auto& f : forced) width = std::max(width, f.record->name.size());
  for (const auto& r : rotary) width = std::max(width, r.record->name.size());
  const int w = static_cast<int>(width);
  if (!forced.empty()) {
    out << "forced oscillation (seed 002 eq. 9; Fourier standard errors: " << errors << ")\n";
    std::snprintf(line, sizeof line, "  %-*s %7s %7s %7s %7s %25s %25s %-16s %7s\n", w, "record", "alpha", "f Hz",
                  "dphi", "phi0", "Cl_beta [1/rad]", "Clp_eff [1/rad]", "loop", "periods");
    out << line;
    for (const auto& f : forced) {
      const auto& d = f.derivatives;
      std::snprintf(line, sizeof line, "  %-*s %7.3f %7.4g %7.3f %7.3f %25s %25s %-16s %7.2f%s\n", w,
                    f.record->name.c_str(), f.motion.alpha * kDegPerRad, f.motion.frequency,
                    f.motion.amplitude * kDegPerRad, f.motion.phi0 * kDegPerRad, pm(d.cl_beta).c_str(),
                    pm(d.clp_eff).c_str(), id::to_string(d.sense).c_str(), d.fit.periods,
                    d.transient.periodic ? "" : "  (not periodic)");
      out << line;
    }
  }
  if (!statics.empty()) {
    out << "static curves (dCl/dphi < 0: stable equilibrium)\n";
    for (const auto& g : statics) {
      std::snprintf(line, sizeof line, "  alpha %7.3f deg  %3zu points  degree %d%s  dCl/dphi(0) = %s  equilibria:",
                    g.alpha * kDegPerRad, g.phi.size(), g.fit.degree, g.fit.odd ? " (odd)" : "",
                    pm(g.fit.slope_at_zero).c_str());
      out << line;
      if (g.fit.equilibria.empty()) out << " none in the data range";
      for (const auto& e : g.fit.equilibria) {
        std::snprintf(line, sizeof line, "  %.4g +- %.2g deg (%s)", e.phi.value * kDegPerRad, e.phi.std * kDegPerRad,
                      e.stable ? "stable" : "unstable");
        out << line;
      }
      out << "\n";
    }
    if (pitchfork) {
      std::snprintf(line, sizeof line, "  pitchfork: alpha = %.4f +- %.2g deg (between %.4g and %.4g deg)",
                    pitchfork->alpha.value * kDegPerRad, pitchfork->alpha.std * kDegPerRad,
                    pitchfork->alpha_below * kDegPerRad, pitchfork->alpha_above * kDegPerRad);
      out << line;
      for (const auto& e : pitchfork->new_equilibria) {
        std::snprintf(line, sizeof line, "  new equilibrium %.4g deg (%s)", e.phi.value * kDegPerRad,
                      e.stable ? "stable" : "unstable");
        out << line;
      }
      out << "\n";
    } else if (statics.size() > 1) {
      out << "  pitchfork: none (dCl/dphi at phi = 0 does not change sign from < 0 to > 0)\n";
    }
  }
  if (!rotary.empty()) {
    out << "rotary (Omega_hat = Omega b / (2 V); dCl/dOmega_hat > 0: propelling, autorotation)\n";
    for (const auto& r : rotary) {
      std::snprintf(line, sizeof line, "  %-*s alpha %7.3f deg  dCl/dOmega_hat = %s %s\n", w, r.record->name.c_str(),
                    r.record->conditions.alpha * kDegPerRad, pm(r.slope.slope).c_str(),
                    r.slope.propelling() ? "propelling" : "damping");
      out << line;
    }
  }
  return out.str();
}

void write_csvs(const OutputStage& stage, const std::vector<ForcedResult>& forced, const std::vector<StaticGroup>& statics,
                const std::vector<RotaryResult>& rotary) {
  auto stream = [] {
    std::ostringstream s;
    s.precision(12);
    return s;
  };
  if (!forced.empty()) {
    std::ostringstream table = stream(), loops = stream(), ellipses = stream();
    table << "name,alpha_deg,frequency_hz,amplitude_deg,phi0_deg,Cl_beta,Cl_beta_std,Clp_eff,Clp_eff_std,"
             "Cl_beta_sin_alpha,Cl_beta_sin_alpha_std,Cl0,Cls,Clc,periods_dropped,periods_used,residual_rms\n";
    loops << "record,t_s,phi_deg,cl,cl_fit,used\n";
    ellipses << "record,phi_deg,cl\n";
    for (const auto& f : forced) {
      const auto& d = f.derivatives;
      const datasets::Record& r = *f.record;
      table << r.name << ',' << r.conditions.alpha * kDegPerRad << ',' << f.motion.frequency << ','
            << f.motion.amplitude * kDegPerRad << ',' << f.motion.phi0 * kDegPerRad << ',' << d.cl_beta.value << ','
            << d.cl_beta.std << ',' << d.clp_eff.value << ',' << d.clp_eff.std << ',' << d.cl_beta_sin_alpha.value
            << ',' << d.cl_beta_sin_alpha.std << ',' << d.fit.mean.value << ',' << d.cls.value << ',' << d.clc.value
            << ',' << d.transient.periods_dropped << ',' << d.fit.periods << ',' << d.fit.residual_rms << '\n';
      const auto& t = r.column("t");
      const auto& phi = r.column("phi");
      const auto& cl = r.column("Cl");
      for (std::size_t i = 0; i < t.size(); ++i)
        loops << r.name << ',' << t[i] << ',' << phi[i] * kDegPerRad << ',' << cl[i] << ',' << d.fit.evaluate(t[i]) << ','
              << (t[i] >= d.transient.start_time - 1e-9 / f.motion.frequency ? 1 : 0) << '\n';
      const id::FourierEllipse e = id::fourier_ellipse(d, f.motion);
      for (std::size_t i = 0; i < e.phi.size(); ++i) ellipses << r.name << ',' << e.phi[i] * kDegPerRad << ',' << e.cl[i] << '\n';
    }
    write_text_atomically(stage.file("derivatives.csv"), table.str());
    write_text_atomically(stage.file("forced_loops.csv"), loops.str());
    write_text_atomically(stage.file("forced_ellipses.csv"), ellipses.str());
  }
  if (!statics.empty()) {
    std::ostringstream points = stream(), curves = stream();
    points << "alpha_deg,phi_deg,cl\n";
    curves << "alpha_deg,phi_deg,cl_fit,cl_fit_std\n";
    for (const auto& g : statics) {
      for (std::size_t i = 0; i < g.phi.size(); ++i)
        points << g.alpha * kDegPerRad << ',' << g.phi[i] * kDegPerRad << ',' << g.cl[i] << '\n';
      constexpr int n = 201;
      for (int i = 0; i < n; ++i) {
        const double phi = g.fit.phi_min + (g.fit.phi_max - g.fit.phi_min) * i / (n - 1);
        const id::Estimate v = g.fit.value(phi);
        curves << g.alpha * kDegPerRad << ',' << phi * kDegPerRad << ',' << v.value << ',' << v.std << '\n';
      }
    }
    write_text_atomically(stage.file("static_points.csv"), points.str());
    write_text_atomically(stage.file("static_curves.csv"), curves.str());
  }
  if (!rotary.empty()) {
    std::ostringstream points = stream();
    points << "record,alpha_deg,omega_hat,cl\n";
    for (const auto& r : rotary) {
      const auto& cl = r.record->column("Cl");
      for (std::size_t i = 0; i < cl.size(); ++i)
        points << r.record->name << ',' << r.record->conditions.alpha * kDegPerRad << ',' << r.omega_hat[i] << ','
               << cl[i] << '\n';
    }
    write_text_atomically(stage.file("rotary_points.csv"), points.str());
  }
}

}  // namespace

int run_derivatives(const DerivativesSettings& s, const CommandContext& context) {
  if (s.harmonics < 1) throw UsageError("--harmonics: expected an integer >= 1 (got " + std::to_string(s.harmonics) + ")");
  require_finite(s.transient_periods, "--transient-periods");
  if (s.transient_periods >= 0 && s.transient_periods != std::floor(s.transient_periods))
    throw UsageError("--transient-periods: expected a whole number of periods (or < 0 for automatic), got " +
                     format_number(s.transient_periods));
  id::ForcedAnalysisOptions forced_options;
  forced_options.fit.harmonics = s.harmonics;
  forced_options.transient.periods = s.transient_periods < 0 ? -1 : static_cast<int>(s.transient_periods);
  if (s.errors == "white") forced_options.fit.residual_model = id::ResidualModel::white;
  else if (s.errors == "newey_west") forced_options.fit.residual_model = id::ResidualModel::newey_west;
  else throw UsageError("--errors: expected newey_west or white, got '" + s.errors + "'");
  id::StaticCurveOptions static_options;
  static_options.degree = s.static_degree < 0 ? -1 : s.static_degree;
  static_options.odd = s.static_odd;
  if (std::string e = static_options.validate(); !e.empty()) throw UsageError("--static-degree: " + e);
  if (!s.json.empty()) check_output_file(s.json, "--json");
  if (!s.out.empty()) check_output_folder(s.out, "--out");

  datasets::Campaign campaign;
  try {
    campaign = datasets::read_campaign(s.campaign);
  } catch (const datasets::CampaignError& e) {
    throw UsageError(e.what());  // names the file and the object
  } catch (const std::exception& e) {
    throw UsageError(s.campaign + ": not a readable campaign store: " + e.what());
  }
  Progress progress(context.err, context.quiet, "derivatives");

  std::vector<ForcedResult> forced;
  std::vector<StaticGroup> statics;
  std::vector<RotaryResult> rotary;
  std::map<double, std::size_t> static_by_alpha;  // exact alpha of the records: one curve per sting angle
  for (const datasets::Record& r : campaign.records) {
    switch (r.kind) {
      case datasets::RecordKind::forced:
        if (!r.forced) throw UsageError(record_context(s, r) + ": forced record without its motion (phi0, amplitude, frequency)");
        forced.push_back(analyse_forced(s, r, forced_options));
        break;
      case datasets::RecordKind::static_points: {
        auto [it, inserted] = static_by_alpha.try_emplace(r.conditions.alpha, statics.size());
        if (inserted) statics.push_back({r.conditions.alpha, {}, {}, {}, {}});
        StaticGroup& g = statics[it->second];
        g.records.push_back(r.name);
        const auto& phi = r.column("phi");
        const auto& cl = r.column("Cl");
        g.phi.insert(g.phi.end(), phi.begin(), phi.end());
        g.cl.insert(g.cl.end(), cl.begin(), cl.end());
        break;
      }
      case datasets::RecordKind::rotary: {
        RotaryResult out;
        out.record = &r;
        try {
          out.omega_hat = id::reduced_rotation_rate(r.column("omega"), r.conditions.span, r.conditions.speed);
          out.slope = id::fit_rotary_slope(out.omega_hat, r.column("Cl"));
        } catch (const std::invalid_argument& e) {
          throw UsageError(record_context(s, r) + ": " + e.what());
        }
        rotary.push_back(std::move(out));
        break;
      }
      case datasets::RecordKind::free:
        break;  // free-to-roll records are for `wingrock identify`
    }
  }
  std::sort(statics.begin(), statics.end(), [](const StaticGroup& a, const StaticGroup& b) { return a.alpha < b.alpha; });
  for (StaticGroup& g : statics) {
    try {
      g.fit = id::fit_static_curve(g.phi, g.cl, static_options);
    } catch (const std::invalid_argument& e) {
      std::string names;
      for (const auto& n : g.records) names += (names.empty() ? "'" : ", '") + n + "'";
      throw UsageError(s.campaign + ": static records " + names + " (alpha " + format_number(g.alpha * kDegPerRad) +
                       " deg): " + e.what());
    }
  }
  std::optional<id::Pitchfork> pitchfork;
  if (statics.size() > 1) {
    std::vector<double> alpha;
    std::vector<id::StaticCurveFit> curves;
    for (const auto& g : statics) {
      alpha.push_back(g.alpha);
      curves.push_back(g.fit);
    }
    pitchfork = id::find_pitchfork(alpha, curves);
  }
  progress.message(std::to_string(forced.size()) + " forced, " + std::to_string(statics.size()) + " static curves, " +
                   std::to_string(rotary.size()) + " rotary records analysed");
  for (const auto& f : forced)
    if (!f.derivatives.transient.periodic) {
      const auto& mismatch = f.derivatives.transient.period_mismatch;
      const int kept = forced_options.transient.min_periods_kept;
      context.err << "wingrock: warning: derivatives: record '" << f.record->name << "': "
                  << (mismatch.empty()
                          ? "too short to check that it is periodic (no more than " + std::to_string(kept) +
                                " whole periods); they were used as they are"
                          : "no two consecutive periods agree (not periodic, or too short; the last pair differs by " +
                                format_number(100.0 * mismatch.back()) + " % of the amplitude); the last " +
                                std::to_string(kept) + " whole periods were used")
                  << "\n";
    }
  json results;
  results["records"] = json::array();
  for (const auto& f : forced) results["records"].push_back(forced_json(f));
  results["static"] = json::array();
  for (const auto& g : statics) results["static"].push_back(static_json(g));
  results["rotary"] = json::array();
  for (const auto& r : rotary) results["rotary"].push_back(rotary_json(r));
  if (pitchfork) {
    json pf;
    estimate_pair(pf, "alpha_deg", pitchfork->alpha, kDegPerRad);
    pf["alpha_below_deg"] = pitchfork->alpha_below * kDegPerRad;
    pf["alpha_above_deg"] = pitchfork->alpha_above * kDegPerRad;
    pf["new_equilibria"] = json::array();
    for (const auto& e : pitchfork->new_equilibria) pf["new_equilibria"].push_back(equilibrium_json(e));
    results["pitchfork"] = pf;
  } else {
    results["pitchfork"] = nullptr;
  }
  results["provenance"] = {{"command", "derivatives"},
                           {"command_line", context.command_line},
                           {"wingrock_version", WINGROCK_VERSION},
                           {"campaign", s.campaign},
                           {"harmonics", s.harmonics},
                           {"transient_periods", forced_options.transient.periods},
                           {"periodicity_sigmas", forced_options.transient.periodicity_sigmas},
                           {"periodicity_tolerance", forced_options.transient.periodicity_tolerance},
                           {"errors", s.errors},
                           {"newey_west_bandwidth_periods", forced_options.fit.bandwidth_periods},
                           {"static_degree", static_options.degree},
                           {"static_max_degree", static_options.max_degree},
                           {"static_odd", static_options.odd}};
  const std::string text = dump_json(results);

  if (!s.out.empty()) {
    OutputStage stage(s.out);
    write_text_atomically(stage.file("derivatives.json"), text);
    write_csvs(stage, forced, statics, rotary);
    if (s.plots) {
      // The scripts are independent (each reads the data files and writes its own plot): run them at
      // once, so the wall time is one python start-up rather than four.
      std::vector<std::string> scripts;
      if (!forced.empty()) scripts.insert(scripts.end(), {"forced_loops.py", "derivatives_vs_alpha.py"});
      if (!statics.empty()) scripts.push_back("static_curves.py");
      if (!rotary.empty()) scripts.push_back("rotary_slopes.py");
      const std::string dir = stage.staging().string();
      std::vector<std::ostringstream> warnings(scripts.size());
      std::vector<std::future<bool>> runs;
      for (std::size_t i = 0; i < scripts.size(); ++i)
        runs.push_back(std::async(std::launch::async, [&, i] { return run_plot_script(scripts[i], {dir}, warnings[i]); }));
      for (std::size_t i = 0; i < scripts.size(); ++i) {
        runs[i].get();
        context.err << warnings[i].str();
      }
    }
    stage.commit();
  }
  if (!s.json.empty()) write_text_atomically(s.json, text);

  context.out << "wingrock derivatives: " << s.campaign << "  (" << forced.size() << " forced, " << statics.size()
              << " static curves, " << rotary.size() << " rotary)\n";
  context.out << table(forced, statics, pitchfork, rotary, s.errors);
  if (!s.out.empty()) context.out << "  results in " << s.out << "\n";
  return 0;
}

}  // namespace wingrock::cli
