#include "wingrock/identify_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "wingrock/datasets/campaign.hpp"
#include "wingrock/identification/equation_error_fit.hpp"
#include "wingrock/identification/lag_fit.hpp"
#include "wingrock/identification/record_selection.hpp"
#include "wingrock/identification/record_signals.hpp"
#include "wingrock/model_setup.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/plotting.hpp"
#include "wingrock/progress.hpp"
#include "wingrock/provenance.hpp"
#include "wingrock/rom/lag_model.hpp"
#include "wingrock/rom/model_file_writer.hpp"

namespace wingrock::cli {

using nlohmann::json;
namespace id = identification;

CLI::App* add_identify_command(CLI::App& app, IdentifySettings& s) {
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Fit a model family (lag, derivative or polynomial) to a campaign per alpha, with standard errors, "
      "correlations, NRMSE, AIC/BIC and hold-out validation; writes a model file for simulate/bifurcate");
  cmd->add_option("CAMPAIGN", s.campaign, "campaign store (HDF5, docs/campaign-format.md)")->required();
  cmd->add_option("--model", s.model, "model family: lag (output error), derivative or polynomial (equation error)")
      ->required();
  cmd->add_option("--alpha", s.alpha_deg, "fit only these sting angles, deg (each must be in the campaign)");
  cmd->add_option("--holdout", s.holdout,
                  "records to validate on, not fit: NAME, frequency_hz=F, amplitude_deg=A, alpha_deg=A, every=N");
  cmd->add_option("--out", s.out, "model file to write (TOML, with the fit report in [fit])")->required();
  cmd->add_option("--json", s.json, "write the fit summary (JSON) to this file");
  cmd->add_option("--plots", s.plots, "folder for model-vs-data plots per record (Cl(t) and Cl-phi loops)");
  cmd->add_option("--terms", s.terms,
                  "polynomial terms by parameter name c_<i>_<j>[_absphi][_absphat] (Cl += c phi^i p_hat^j ...); "
                  "default c_1_0 c_0_1 c_3_0 c_2_1 c_1_2");
  cmd->add_option("--loss", s.loss, "robust loss: none, huber, cauchy (derivative/polynomial also soft_l1, arctan)")
      ->capture_default_str();
  cmd->add_option("--loss-scale", s.loss_scale, "residual size (Cl) where the robust loss bends, > 0")
      ->capture_default_str();
  return cmd;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A sting angle in degrees as the campaign gave it: the shortest decimal that converts back to the
// same radians (20 rather than 19.999999999999996).
double alpha_deg(double radians) { return std::strtod(rom::degrees_text(radians).c_str(), nullptr); }

// ---- TOML text of the fit report -------------------------------------------------------------------

std::string toml_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  std::string s = buffer;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += static_cast<char>(ch);
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (ch < 0x20 || ch == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", ch);
      out += buffer;
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out + "\"";
}

template <typename T, typename F>
std::string toml_list(const std::vector<T>& values, F format) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + format(values[i]);
  return s + "]";
}

std::string toml_matrix(const Eigen::MatrixXd& m) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    s += i ? ",\n  [" : "\n  [";
    for (Eigen::Index j = 0; j < m.cols(); ++j) s += (j ? ", " : "") + toml_number(m(i, j));
    s += "]";
  }
  return s + (m.rows() ? "\n]" : "]");
}

// ---- What a fit gives the command, whatever the family ----------------------------------------------

struct FitOutcome {
  id::FitReport report;
  std::unique_ptr<rom::RollModel> model;
  std::vector<std::string> records_used, holdout_records, ignored_records;
  std::string method;  // one line for the report
  // Cl of the model along one record of the selection.
  std::function<std::vector<double>(const datasets::Record&)> model_cl;
};

// Cl of an identified lag model along a record it was not fitted to (a held-out alpha): Cl_v simulated
// through the measured phi(t), p(t) from the steady start, as lag_fit.hpp does, with the coefficients
// interpolated at the record's alpha.
std::vector<double> lag_model_cl(const rom::LagModel& m, const datasets::Record& r) {
  const double alpha = r.conditions.alpha;
  const auto coefficient = [&](const rom::AlphaCoefficient& c) { return c.evaluate(alpha, c.default_parameter()).value; };
  const std::vector<double>& phi = r.column("phi");
  if (r.kind == datasets::RecordKind::static_points) {
    std::vector<double> out(phi.size());
    for (std::size_t i = 0; i < phi.size(); ++i) out[i] = m.cl_static().evaluate(alpha, phi[i]).value;
    return out;
  }
  const std::vector<double> p = id::roll_rate(r);
  const double tau1 = coefficient(m.tau1()), tau2 = coefficient(m.tau2()), clp = coefficient(m.cl_p());
  std::vector<double> u(phi.size());
  for (std::size_t i = 0; i < phi.size(); ++i) u[i] = m.cl_static().evaluate(alpha, phi[i] - tau2 * p[i]).value;
  std::vector<double> cl = id::simulate_lag_response(r.column("t"), u, tau1, u.front());
  const double k_phat = r.conditions.span / (2.0 * r.conditions.speed);
  for (std::size_t i = 0; i < cl.size(); ++i) cl[i] += clp * p[i] * k_phat;
  return cl;
}

// Residual statistics of a record against model Cl.
id::RecordResidual residual_of(const datasets::Record& r, const std::vector<double>& model, double& range) {
  const std::vector<double>& data = r.column("Cl");
  id::RecordResidual out;
  out.record = r.name;
  out.samples = data.size();
  out.holdout = true;
  double squares = 0.0;
  for (std::size_t i = 0; i < data.size(); ++i) squares += (model[i] - data[i]) * (model[i] - data[i]);
  out.rms = data.empty() ? kNaN : std::sqrt(squares / static_cast<double>(data.size()));
  const auto [lo, hi] = std::minmax_element(data.begin(), data.end());
  range = data.empty() ? 0.0 : *hi - *lo;
  out.nrmse = range > 0 ? out.rms / range : kNaN;
  return out;
}

FitOutcome fit_lag(const std::vector<datasets::Record>& records, const id::RecordSelection& selection,
                   const rom::RigParameters& rig, id::LagFitOptions o) {
  // Groups with records to fit go to the lag fit (their hold-outs by name); a group whose records are
  // all held out is evaluated here with the model interpolated in alpha.
  std::vector<const id::RecordGroup*> unfitted;
  for (const id::RecordGroup& g : selection.groups) {
    if (g.fit.empty()) {
      unfitted.push_back(&g);
      continue;
    }
    o.alphas.push_back(g.alpha);
    for (std::size_t i : g.holdout) o.holdout.push_back(records[i].name);
  }

  auto result = std::make_shared<id::LagFitResult>(fit_lag_model(records, rig, o));
  std::unique_ptr<rom::LagModel> model = id::make_lag_model(*result);
  auto shared_model = std::make_shared<rom::LagModel>(*model);

  FitOutcome out;
  out.report = result->report;
  out.model = std::move(model);
  out.records_used = result->records_used;
  out.holdout_records = result->holdout_records;
  out.method = "output error (NLopt " + o.global_algorithm + " global search, Ceres polish)";
  std::set<std::string> fitted_alpha_records(result->records_used.begin(), result->records_used.end());
  fitted_alpha_records.insert(result->holdout_records.begin(), result->holdout_records.end());
  out.model_cl = [result, shared_model, fitted_alpha_records](const datasets::Record& r) {
    if (!fitted_alpha_records.count(r.name)) return lag_model_cl(*shared_model, r);
    if (r.kind == datasets::RecordKind::static_points) return lag_model_cl(*shared_model, r);
    return id::simulate_lag_record(*result, r);
  };
  for (const id::RecordGroup* g : unfitted) {
    id::AlphaFit fit;
    fit.alpha = g->alpha;
    fit.solver_summary = "not fitted: every record held out (evaluated with the model interpolated in alpha)";
    fit.nrmse = kNaN;
    double squares = 0.0, samples = 0.0, ranges = 0.0;
    for (std::size_t i : g->holdout) {
      double range = 0.0;
      fit.records.push_back(residual_of(records[i], lag_model_cl(*shared_model, records[i]), range));
      const double n = static_cast<double>(fit.records.back().samples);
      squares += fit.records.back().rms * fit.records.back().rms * n;
      samples += n;
      ranges += range * n;
      out.holdout_records.push_back(records[i].name);
    }
    fit.holdout_nrmse = ranges > 0 ? std::sqrt(squares / samples) / (ranges / samples) : kNaN;
    const auto pos = std::find_if(out.report.groups.begin(), out.report.groups.end(),
                                  [&](const id::AlphaFit& f) { return f.alpha > g->alpha; });
    out.report.groups.insert(pos, std::move(fit));
  }
  return out;
}

// The equation-error options from the settings. Throws UsageError naming the option.
id::EquationErrorOptions equation_error_options(id::EquationErrorFamily family, const IdentifySettings& s) {
  id::EquationErrorOptions o;
  o.family = family;
  if (!s.terms.empty()) {
    if (family != id::EquationErrorFamily::polynomial) throw UsageError("--terms: only the polynomial family has terms");
    o.terms.clear();
    for (const std::string& name : s.terms) {
      const auto term = id::parse_term_parameter_name(name);
      if (!term)
        throw UsageError("--terms: '" + name + "' is not a term name (expected c_<i>_<j> with powers 0..9, "
                         "optionally _absphi and/or _absphat, e.g. c_2_1 or c_0_1_absphi)");
      o.terms.push_back(*term);
    }
  }
  o.robust_loss = s.loss;
  o.robust_loss_scale = s.loss_scale;
  if (const std::string e = o.validate(); !e.empty()) {
    if (e.find("robust_loss") != std::string::npos) throw UsageError("--loss: " + e);
    throw UsageError("--terms: " + e);
  }
  return o;
}

// The lag options the settings fix (the groups and hold-outs come from the selection).
id::LagFitOptions lag_options(const IdentifySettings& s) {
  if (s.loss != "none" && s.loss != "huber" && s.loss != "cauchy")
    throw UsageError("--loss: the lag fit takes none, huber or cauchy, got '" + s.loss + "'");
  if (!s.terms.empty()) throw UsageError("--terms: only the polynomial family has terms");
  id::LagFitOptions o;
  o.robust_loss = s.loss;
  o.robust_loss_scale = s.loss_scale;
  o.alpha_tolerance = id::kAlphaMatchToleranceDeg * kRadPerDeg;
  if (const std::string e = o.validate(); !e.empty()) throw UsageError("lag fit: " + e);
  return o;
}

FitOutcome fit_equation_error(const std::vector<datasets::Record>& records, const id::RecordSelection& selection,
                              const id::EquationErrorOptions& o) {
  auto result = std::make_shared<id::EquationErrorResult>(id::fit_equation_error(records, selection, o));
  FitOutcome out;
  out.report = result->report;
  out.model = result->model->clone();
  for (std::size_t i : selection.fit_records()) out.records_used.push_back(records[i].name);
  for (std::size_t i : selection.holdout_records()) out.holdout_records.push_back(records[i].name);
  out.method = "equation error (Ceres, linear in the parameters)";
  out.model_cl = [result](const datasets::Record& r) { return id::equation_error_model_cl(*result, r); };
  return out;
}

std::vector<std::string> all_warnings(const id::FitReport& report) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  auto add = [&](const std::string& w) {
    if (seen.insert(w).second) out.push_back(w);
  };
  for (const std::string& w : report.warnings) add(w);
  for (const id::AlphaFit& g : report.groups)
    for (const std::string& w : g.warnings) add(w);
  return out;
}

std::string fit_report_toml(const FitOutcome& fit, const IdentifySettings& s, const CommandContext& context,
                            const std::vector<std::string>& warnings) {
  auto str = [](const std::string& x) { return toml_string(x); };
  std::ostringstream o;
  o << "[fit]\n";
  o << "family = " << toml_string(fit.report.family) << "\n";
  o << "method = " << toml_string(fit.method) << "\n";
  o << "campaign = " << toml_string(s.campaign) << "\n";
  o << "command_line = " << toml_string(context.command_line) << "\n";
  o << "wingrock_version = " << toml_string(WINGROCK_VERSION) << "\n";
  o << "records = " << toml_list(fit.records_used, str) << "\n";
  o << "holdout_records = " << toml_list(fit.holdout_records, str) << "\n";
  o << "nrmse = " << toml_number(fit.report.nrmse()) << "\n";
  o << "holdout_nrmse = " << toml_number(fit.report.holdout_nrmse()) << "\n";
  o << "aic = " << toml_number(fit.report.aic()) << "\n";
  o << "bic = " << toml_number(fit.report.bic()) << "\n";
  o << "warnings = " << toml_list(warnings, str) << "\n";
  for (const id::AlphaFit& g : fit.report.groups) {
    o << "\n[[fit.groups]]\n";
    o << "alpha_deg = " << toml_number(alpha_deg(g.alpha)) << "\n";
    o << "observations = " << g.observations << "\n";
    o << "ssr = " << toml_number(g.ssr) << "\n";
    o << "aic = " << toml_number(g.aic) << "\n";
    o << "bic = " << toml_number(g.bic) << "\n";
    o << "nrmse = " << toml_number(g.nrmse) << "\n";
    o << "holdout_nrmse = " << toml_number(g.holdout_nrmse) << "\n";
    std::vector<std::string> names;
    std::vector<double> value, std_error, lower, upper;
    std::vector<bool> at_bound;
    for (const id::ParameterEstimate& p : g.parameters) {
      names.push_back(p.name);
      value.push_back(p.estimate.value);
      std_error.push_back(p.estimate.std);
      lower.push_back(p.lower);
      upper.push_back(p.upper);
      at_bound.push_back(p.at_bound);
    }
    o << "parameters = " << toml_list(names, str) << "\n";
    o << "value = " << toml_list(value, toml_number) << "\n";
    o << "std = " << toml_list(std_error, toml_number) << "\n";
    o << "lower = " << toml_list(lower, toml_number) << "\n";
    o << "upper = " << toml_list(upper, toml_number) << "\n";
    o << "at_bound = " << toml_list(at_bound, [](bool b) { return std::string(b ? "true" : "false"); }) << "\n";
    if (g.correlation.rows() == static_cast<Eigen::Index>(g.parameters.size()) && !g.parameters.empty()) {
      Eigen::MatrixXd covariance = g.correlation;
      for (Eigen::Index i = 0; i < covariance.rows(); ++i)
        for (Eigen::Index j = 0; j < covariance.cols(); ++j)
          covariance(i, j) *= std_error[static_cast<std::size_t>(i)] * std_error[static_cast<std::size_t>(j)];
      o << "correlation = " << toml_matrix(g.correlation) << "\n";
      o << "covariance = " << toml_matrix(covariance) << "\n";
    }
    std::vector<std::string> rec_names;
    std::vector<double> rec_rms, rec_nrmse, rec_samples;
    std::vector<bool> rec_holdout;
    for (const id::RecordResidual& r : g.records) {
      rec_names.push_back(r.record);
      rec_samples.push_back(static_cast<double>(r.samples));
      rec_rms.push_back(r.rms);
      rec_nrmse.push_back(r.nrmse);
      rec_holdout.push_back(r.holdout);
    }
    o << "record_names = " << toml_list(rec_names, str) << "\n";
    o << "record_samples = " << toml_list(rec_samples, [](double n) { return std::to_string(static_cast<long long>(n)); }) << "\n";
    o << "record_rms = " << toml_list(rec_rms, toml_number) << "\n";
    o << "record_nrmse = " << toml_list(rec_nrmse, toml_number) << "\n";
    o << "record_holdout = " << toml_list(rec_holdout, [](bool b) { return std::string(b ? "true" : "false"); }) << "\n";
    o << "solver = " << toml_string(g.solver_summary) << "\n";
  }
  return o.str();
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json summary_json(const FitOutcome& fit, const IdentifySettings& s, const CommandContext& context,
                  const std::vector<std::string>& warnings, const std::vector<datasets::Record>& records) {
  json j;
  j["command"] = "identify";
  j["command_line"] = context.command_line;
  j["wingrock_version"] = WINGROCK_VERSION;
  j["campaign"] = s.campaign;
  j["model"] = fit.report.family;
  j["model_file"] = s.out;
  j["method"] = fit.method;
  json alphas = json::array();
  json parameters = json::object(), correlations = json::array(), list = json::array();
  for (const id::AlphaFit& g : fit.report.groups) {
    alphas.push_back(alpha_deg(g.alpha));
    std::vector<std::string> names;
    for (const id::ParameterEstimate& p : g.parameters) {
      names.push_back(p.name);
      if (!parameters.contains(p.name)) parameters[p.name] = json::array();
      parameters[p.name].push_back({{"alpha_deg", alpha_deg(g.alpha)},
                                    {"value", number_or_null(p.estimate.value)},
                                    {"std", number_or_null(p.estimate.std)},
                                    {"at_bound", p.at_bound}});
    }
    json matrix = nullptr;
    if (g.correlation.rows() == static_cast<Eigen::Index>(names.size()) && !names.empty()) {
      matrix = json::array();
      for (Eigen::Index a = 0; a < g.correlation.rows(); ++a) {
        json row = json::array();
        for (Eigen::Index b = 0; b < g.correlation.cols(); ++b) row.push_back(number_or_null(g.correlation(a, b)));
        matrix.push_back(row);
      }
    }
    correlations.push_back({{"alpha_deg", alpha_deg(g.alpha)}, {"parameters", names}, {"matrix", matrix}});
    for (const id::RecordResidual& r : g.records) {
      const datasets::Record* rec = nullptr;
      for (const auto& x : records)
        if (x.name == r.record) rec = &x;
      list.push_back({{"name", r.record},
                      {"kind", rec ? std::string(datasets::to_string(rec->kind)) : std::string()},
                      {"alpha_deg", alpha_deg(g.alpha)},
                      {"samples", r.samples},
                      {"rms", number_or_null(r.rms)},
                      {"nrmse", number_or_null(r.nrmse)},
                      {"holdout", r.holdout}});
    }
  }
  j["alpha_deg"] = alphas;
  j["parameters"] = parameters;
  j["correlations"] = correlations;
  j["nrmse"] = number_or_null(fit.report.nrmse());
  j["holdout_nrmse"] = number_or_null(fit.report.holdout_nrmse());
  j["aic"] = number_or_null(fit.report.aic());
  j["bic"] = number_or_null(fit.report.bic());
  j["records"] = list;
  j["ignored_records"] = fit.ignored_records;
  j["warnings"] = warnings;
  return j;
}

std::string g10(double v) { return format_number(v); }

}  // namespace

int run_identify(const IdentifySettings& s, const CommandContext& context) {
  // Everything the user gave is checked before the campaign is read.
  const bool lag = s.model == "lag";
  const auto family = id::parse_equation_error_family(s.model);
  if (!lag && !family)
    throw UsageError("--model: unknown model family '" + s.model + "' (expected lag, derivative or polynomial)");
  for (double a : s.alpha_deg) require_finite(a, "--alpha");
  require_finite(s.loss_scale, "--loss-scale", true);
  std::vector<id::HoldoutSpec> specs;
  try {
    for (const std::string& spec : s.holdout) specs.push_back(id::parse_holdout_spec(spec));
  } catch (const id::SelectionError& e) {
    throw UsageError(std::string("--holdout: ") + e.what());
  }
  std::optional<id::LagFitOptions> lag_settings;
  std::optional<id::EquationErrorOptions> equation_settings;
  if (lag) lag_settings = lag_options(s);
  else equation_settings = equation_error_options(*family, s);
  check_output_file(s.out, "--out");
  if (!s.json.empty()) check_output_file(s.json, "--json");
  if (!s.plots.empty()) check_output_folder(s.plots, "--plots");

  datasets::Campaign campaign;
  try {
    campaign = datasets::read_campaign(s.campaign);
  } catch (const datasets::CampaignError& e) {
    throw UsageError(e.what());
  } catch (const std::exception& e) {
    throw UsageError(s.campaign + ": not a readable campaign store: " + e.what());
  }
  const std::vector<datasets::Record>& records = campaign.records;

  Progress progress(context.err, context.quiet, "identify");
  id::SelectionOptions selection_options;
  selection_options.alpha_deg = s.alpha_deg;
  selection_options.holdout = s.holdout;
  id::RecordSelection selection;
  rom::RigParameters rig;
  try {
    selection = id::select_records(records, selection_options);
    std::vector<std::size_t> used = selection.fit_records();
    const std::vector<std::size_t> held = selection.holdout_records();
    used.insert(used.end(), held.begin(), held.end());
    // Values the fitted records lack (a CFD campaign's forced runs have no inertia) come from the store's
    // other records of the same rig (its free-to-roll releases).
    std::vector<std::size_t> others;
    for (std::size_t i = 0; i < records.size(); ++i)
      if (std::find(used.begin(), used.end(), i) == used.end()) others.push_back(i);
    rig = id::common_rig(records, used, others);
  } catch (const id::SelectionError& e) {
    throw UsageError(s.campaign + ": " + e.what());
  }
  progress.message(std::to_string(selection.groups.size()) + " alpha group(s), " +
                   std::to_string(selection.fit_records().size()) + " records to fit, " +
                   std::to_string(selection.holdout_records().size()) + " held out; fitting the " + s.model + " model");

  FitOutcome fit;
  try {
    fit = lag ? fit_lag(records, selection, rig, *lag_settings) : fit_equation_error(records, selection, *equation_settings);
  } catch (const std::invalid_argument& e) {
    throw UsageError(s.campaign + ": " + e.what());  // the data cannot support the fit asked for
  }
  for (std::size_t i : selection.ignored) fit.ignored_records.push_back(records[i].name);
  const std::vector<std::string> warnings = all_warnings(fit.report);

  // The model file: rig, identified model, fit report.
  rom::ModelFileWriteOptions write;
  std::string alpha_list;
  for (const id::AlphaFit& g : fit.report.groups) alpha_list += (alpha_list.empty() ? "" : ", ") + g10(alpha_deg(g.alpha));
  write.header_comment = "Identified by wingrock " + std::string(WINGROCK_VERSION) + " identify: " + s.model + " model, " +
                         fit.method + ",\nfrom " + s.campaign + " (" + std::to_string(fit.records_used.size()) +
                         " records fitted, " + std::to_string(fit.holdout_records.size()) + " held out; alpha_deg = " +
                         alpha_list + ").\nCommand: " + context.command_line +
                         "\nThe fit report is in [fit] at the end (the model reader does not interpret it).";
  write.fit_toml = fit_report_toml(fit, s, context, warnings);
  const std::string model_text = rom::model_file_toml(rig, *fit.model, write);
  const json summary = summary_json(fit, s, context, warnings, records);
  const std::string summary_text = dump_json(summary);

  if (!s.plots.empty()) {
    OutputStage stage(s.plots);
    std::ostringstream csv;
    csv.precision(12);
    csv << "record,kind,alpha_deg,holdout,t_s,phi_deg,cl_data,cl_model\n";
    std::set<std::string> held(fit.holdout_records.begin(), fit.holdout_records.end());
    for (const id::AlphaFit& g : fit.report.groups)
      for (const id::RecordResidual& rr : g.records) {
        const datasets::Record* r = campaign.find(rr.record);
        if (!r) continue;
        const std::vector<double> model_cl = fit.model_cl(*r);
        const std::vector<double>& phi = r->column("phi");
        const std::vector<double>& cl = r->column("Cl");
        const bool has_t = r->has_column("t");
        for (std::size_t i = 0; i < cl.size(); ++i) {
          csv << r->name << ',' << datasets::to_string(r->kind) << ',' << alpha_deg(r->conditions.alpha) << ','
              << (held.count(r->name) ? 1 : 0) << ',';
          if (has_t) csv << r->column("t")[i];
          csv << ',' << phi[i] * kDegPerRad << ',' << cl[i] << ',' << model_cl[i] << '\n';
        }
      }
    write_text_atomically(stage.file("model_vs_data.csv"), csv.str());
    write_text_atomically(stage.file("identify.json"), summary_text);
    run_plot_script("model_vs_data.py",
                    {stage.file("model_vs_data.csv").string(), stage.file("identify.json").string(), stage.staging().string()},
                    context.err);
    stage.commit();
  }
  write_text_atomically(s.out, model_text);
  if (!s.json.empty()) write_text_atomically(s.json, summary_text);

  for (const std::string& w : warnings) context.err << "wingrock: warning: " << w << "\n";
  context.out << "wingrock identify: " << s.campaign << "  model " << s.model << "  " << fit.report.groups.size()
              << " alpha group(s), " << fit.records_used.size() << " records fitted, " << fit.holdout_records.size()
              << " held out\n";
  for (const id::AlphaFit& g : fit.report.groups) {
    context.out << "  alpha " << g10(alpha_deg(g.alpha)) << " deg:";
    if (g.parameters.empty()) context.out << " (held out, not fitted)";
    for (const id::ParameterEstimate& p : g.parameters)
      context.out << "  " << p.name << " = " << id::format_estimate(p.estimate) << (p.at_bound ? " (at bound)" : "");
    char stats[160];
    if (!std::isnan(g.nrmse)) {
      std::snprintf(stats, sizeof stats, "  NRMSE %.4g", g.nrmse);
      context.out << stats;
    }
    if (!std::isnan(g.holdout_nrmse)) {
      std::snprintf(stats, sizeof stats, " (hold-out %.4g)", g.holdout_nrmse);
      context.out << stats;
    }
    context.out << "\n";
  }
  char totals[200];
  std::snprintf(totals, sizeof totals, "  NRMSE %.4g", fit.report.nrmse());
  context.out << totals;
  if (!std::isnan(fit.report.holdout_nrmse())) {
    std::snprintf(totals, sizeof totals, "  hold-out NRMSE %.4g", fit.report.holdout_nrmse());
    context.out << totals;
  }
  std::snprintf(totals, sizeof totals, "  AIC %.6g  BIC %.6g  warnings %zu\n", fit.report.aic(), fit.report.bic(),
                warnings.size());
  context.out << totals;
  context.out << "  model written to " << s.out << "\n";
  return 0;
}

}  // namespace wingrock::cli
