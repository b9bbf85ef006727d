#include "wingrock/pipeline_file.hpp"

#include <filesystem>
#include <sstream>

#include <toml++/toml.h>

namespace wingrock::cli {
namespace {

namespace fs = std::filesystem;

OptionSpec optional(OptionSpec s) {
  s.optional = true;
  return s;
}

OptionTable make_table() {
  using T = OptionType;
  OptionTable t;
  t.declare(optional(option_spec("input.store", T::string, {}, "",
                         "campaign store (HDF5, docs/campaign-format.md); relative to the pipeline file")));
  t.declare(optional(option_spec("input.campaign", T::string, {}, "",
                         "campaign file run first by `wingrock campaign` (its store is then the input); "
                         "exactly one of input.store and input.campaign")));
  t.declare(option_spec("identify.family", T::choice, std::string("lag"), "",
                "model family fitted with covariance and used for bifurcation and predictions", {},
                {"lag", "derivative", "polynomial"}));
  t.declare(option_spec("identify.fit_free_records", T::boolean, false, "",
                "fit the store's free-to-roll records too; by default they are held out (evaluated with the "
                "fitted model, not fitted) so that the cross-check against the coupled CFD releases is independent"));
  t.declare(option_spec("bifurcate.from", T::number, 15.0, "deg", "start of the alpha range", in_range(-90, 90)));
  t.declare(option_spec("bifurcate.to", T::number, 35.0, "deg", "end of the alpha range (> from)", in_range(-90, 90)));
  t.declare(option_spec("bifurcate.amplitude_alpha", T::number, 30.0, "deg",
                "alpha at which the limit-cycle amplitude and its sigma are reported", in_range(-90, 90)));
  t.declare(option_spec("bifurcate.cycles", T::boolean, true, "", "continue limit cycles from the Hopf points"));
  t.declare(option_spec("uncertainty.fd_relative_step", T::number, 1e-3, "",
                "finite-difference step of the sensitivities, relative to each parameter's standard error",
                in_range(1e-8, 1.0)));
  t.declare(option_spec("uncertainty.monte_carlo", T::integer, std::int64_t{0}, "",
                "parameter sets sampled from the covariance to check the linearised sigma (0 = none)",
                in_range(0, 10000)));
  t.declare(option_spec("uncertainty.seed", T::integer, std::int64_t{1}, "", "seed of the Monte-Carlo sample",
                in_range(0, 4294967295.0)));
  t.declare(optional(option_spec("predict.alpha", T::number_array, {}, "deg",
                         "free-to-roll conditions: sting angles (default: those of the store's free records)")));
  t.declare(optional(option_spec("predict.phi0", T::number_array, {}, "deg",
                         "free-to-roll conditions: release roll angles, one per predict.alpha")));
  t.declare(option_spec("predict.duration", T::number, 60.0, "s", "simulated time of each prediction", greater_than(0)));
  t.declare(optional(option_spec("basins.alpha", T::number_array, {}, "deg", "sting angles of basin maps (default: none)")));
  t.declare(option_spec("basins.grid", T::integer, std::int64_t{9}, "", "releases per axis (N x N)", in_range(2, 201)));
  t.declare(option_spec("basins.phi0_max", T::number, 40.0, "deg", "release roll angles in [-max, max]", greater_than(0)));
  t.declare(option_spec("basins.p0_max", T::number, 200.0, "deg/s", "release roll rates in [-max, max]", greater_than(0)));
  t.declare(option_spec("basins.duration", T::number, 40.0, "s", "simulated time per release", greater_than(0)));
  t.declare(optional(option_spec("reference.file", T::string, {}, "",
                         "reference values (TOML, e.g. datasets/reference/seed-values.toml), shown cited, "
                         "never as computed")));
  t.declare(option_spec("report.dir", T::string, std::string("pipeline-report"), "",
                "output folder: stage folders, report.html, summary.json; relative to the pipeline file"));
  t.declare(option_spec("report.plots", T::boolean, true, "", "draw the figures (matplotlib) and embed them"));
  return t;
}

std::string resolve(const fs::path& base, const std::string& p) {
  if (p.empty()) return p;
  const fs::path q(p);
  return (q.is_absolute() ? q : base / q).lexically_normal().string();
}

}  // namespace

const OptionTable& pipeline_options() {
  static const OptionTable table = make_table();
  return table;
}

std::string pipeline_options_markdown() {
  return pipeline_options().markdown({
      {"input", "Where the data come from: an existing campaign store, or a campaign file run first."},
      {"identify", "The model family fitted to the store's records (with parameter covariance)."},
      {"bifurcate", "The bifurcation diagram versus alpha and where the cycle amplitude is reported."},
      {"uncertainty", "Linearised propagation of the parameter covariance to the Hopf alpha and the cycle "
                      "amplitude, optionally checked by a Monte-Carlo sample."},
      {"predict", "ROM free-to-roll releases (simulate)."},
      {"basins", "Basins of attraction of the ROM."},
      {"reference", "Reference data (cited, not computed) shown in the cross-check table."},
      {"report", "Output folder and figures."},
  });
}

PipelineSettings load_pipeline_file(const std::string& path, const std::string& campaign) {
  ResolvedOptions r = pipeline_options().load_file(path);  // validates the file as written first
  if (!campaign.empty()) {
    toml::table table = toml::parse_file(path);
    if (!table.contains("input")) table.insert("input", toml::table{});
    toml::table& input = *table["input"].as_table();
    input.erase("store");
    input.insert_or_assign("campaign", fs::absolute(campaign).lexically_normal().string());
    std::ostringstream text;
    text << table;
    r = pipeline_options().load_string(text.str(), path + " (input.campaign from --campaign)");
  }
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  PipelineSettings s;
  s.source = path;
  s.resolved_toml = r.to_toml();
  const bool has_store = r.has("input.store"), has_campaign = r.has("input.campaign");
  if (has_store == has_campaign)
    throw OptionError(path + ": give exactly one of 'input.store' and 'input.campaign'");
  if (has_store) s.store = resolve(base, r.string("input.store"));
  if (has_campaign) s.campaign = resolve(base, r.string("input.campaign"));
  s.family = r.string("identify.family");
  s.fit_free = r.boolean("identify.fit_free_records");
  s.from_deg = r.number("bifurcate.from");
  s.to_deg = r.number("bifurcate.to");
  if (!(s.to_deg > s.from_deg))
    throw OptionError(r.where("bifurcate.to") + ": key 'bifurcate.to': expected > bifurcate.from (" +
                      std::to_string(s.from_deg) + "), got " + std::to_string(s.to_deg));
  s.amplitude_alpha_deg = r.number("bifurcate.amplitude_alpha");
  s.cycles = r.boolean("bifurcate.cycles");
  s.fd_relative_step = r.number("uncertainty.fd_relative_step");
  s.monte_carlo = static_cast<int>(r.integer("uncertainty.monte_carlo"));
  s.seed = static_cast<unsigned>(r.integer("uncertainty.seed"));
  if (r.has("predict.alpha")) s.predict_alpha_deg = r.numbers("predict.alpha");
  if (r.has("predict.phi0")) s.predict_phi0_deg = r.numbers("predict.phi0");
  if (s.predict_alpha_deg.size() != s.predict_phi0_deg.size())
    throw OptionError((r.has("predict.phi0") ? r.where("predict.phi0") : path) +
                      ": key 'predict.phi0': expected one value per predict.alpha (" +
                      std::to_string(s.predict_alpha_deg.size()) + "), got " +
                      std::to_string(s.predict_phi0_deg.size()));
  s.predict_duration = r.number("predict.duration");
  if (r.has("basins.alpha")) s.basins_alpha_deg = r.numbers("basins.alpha");
  s.basins_grid = static_cast<int>(r.integer("basins.grid"));
  s.basins_phi0_max = r.number("basins.phi0_max");
  s.basins_p0_max = r.number("basins.p0_max");
  s.basins_duration = r.number("basins.duration");
  if (r.has("reference.file")) s.reference = resolve(base, r.string("reference.file"));
  s.report_dir = resolve(base, r.string("report.dir"));
  s.plots = r.boolean("report.plots");
  return s;
}

}  // namespace wingrock::cli
