#include "wingrock/run_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "wingrock/basins_command.hpp"
#include "wingrock/bifurcate_command.hpp"
#include "wingrock/campaign_command.hpp"
#include "wingrock/cli.hpp"
#include "wingrock/datasets/campaign.hpp"
#include "wingrock/derivatives_command.hpp"
#include "wingrock/identify_command.hpp"
#include "wingrock/model_setup.hpp"
#include "wingrock/cfd_cross_check.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/pipeline_file.hpp"
#include "wingrock/pipeline_report.hpp"
#include "wingrock/pipeline_uncertainty.hpp"
#include "wingrock/plotting.hpp"
#include "wingrock/provenance.hpp"
#include "wingrock/rom/model_file.hpp"
#include "wingrock/simulate_command.hpp"

namespace wingrock::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// FNV-1a 64 as 16 hex digits.
struct Fingerprint {
  std::uint64_t h = 1469598103934665603ull;
  Fingerprint& add(std::string_view s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // separator, so ("ab","c") != ("a","bc")
    h *= 1099511628211ull;
    return *this;
  }
  Fingerprint& add(double v) {
    std::ostringstream s;
    s << std::setprecision(17) << v;
    return add(s.str());
  }
  std::string hex() const {
    std::ostringstream s;
    s << std::hex << std::setw(16) << std::setfill('0') << h;
    return s.str();
  }
};

struct Stage {
  std::string name;
  fs::path dir;
  std::string fingerprint;
  bool cached = false;
};

// A stage is cached when its fingerprint.txt holds `fp`; otherwise its folder is emptied and `work` runs,
// then fingerprint.txt is written (atomically) last, so an interrupted stage never looks complete.
template <class Work>
Stage run_stage(const std::string& name, const fs::path& root, const std::string& fp, bool force,
                const std::string& resolved_pipeline, const CommandContext& ctx, Work work) {
  Stage s{name, root / "stages" / name, fp, false};
  const fs::path marker = s.dir / "fingerprint.txt";
  if (!force && fs::exists(marker) && read_text(marker) == fp + "\n") {
    s.cached = true;
    if (!ctx.quiet) ctx.err << "run: stage " << name << ": cached (fingerprint " << fp << ")\n";
    return s;
  }
  if (!ctx.quiet) ctx.err << "run: stage " << name << ": running\n";
  fs::remove_all(s.dir);
  fs::create_directories(s.dir);
  write_text_atomically(s.dir / "pipeline.toml", resolved_pipeline);
  work(s.dir);
  write_text_atomically(marker, fp + "\n");
  return s;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("run: expected output '" + p.string() + "' is missing");
  return json::parse(in);
}

double jnum(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}

// Amplitude, frequency and attractor of a recorded free-to-roll history from its last third.
json analyse_free_record(const datasets::Record& r) {
  const auto& t = r.column("t");
  const auto& phi = r.column("phi");
  const std::size_t n = phi.size(), start = n - n / 3;
  double lo = phi[start], hi = phi[start], mean = 0.0;
  for (std::size_t i = start; i < n; ++i) {
    lo = std::min(lo, phi[i]);
    hi = std::max(hi, phi[i]);
    mean += phi[i];
  }
  mean /= static_cast<double>(n - start);
  const double amp = 0.5 * (hi - lo) * kDegPerRad;
  std::vector<double> up;  // upward mean crossings, linearly interpolated
  for (std::size_t i = start + 1; i < n; ++i)
    if (phi[i - 1] < mean && phi[i] >= mean)
      up.push_back(t[i - 1] + (mean - phi[i - 1]) / (phi[i] - phi[i - 1]) * (t[i] - t[i - 1]));
  const double freq = up.size() >= 2 ? (up.size() - 1) / (up.back() - up.front()) : kNaN;
  const std::string attractor = amp < 0.5 ? "equilibrium" : (up.size() >= 3 ? "limit_cycle" : "other");
  return json{{"record", r.name}, {"alpha_deg", r.conditions.alpha * kDegPerRad},
              {"phi0_deg", release_angle_deg(r)}, {"amplitude_deg", amp},
              {"frequency_hz", freq}, {"attractor", attractor}};
}

std::string tag(double v) {
  std::string s = format_number(v);
  for (char& c : s)
    if (c == '.') c = 'p';
    else if (c == '-') c = 'm';
  return s;
}

// The bifurcation diagram with the uncertainty band (matplotlib, reads summary.json + uncertainty.json).
const char* kBandScript = R"PY(
import json, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d = json.load(open(sys.argv[1])); u = json.load(open(sys.argv[2])); out = sys.argv[3]
fig, ax = plt.subplots(figsize=(7, 4.2))
h, sh = u.get("hopf_alpha_deg"), u.get("hopf_sigma_deg")
for b in d.get("branches", []):
    pts = b.get("points", [])
    if not pts: continue
    a = [p.get("alpha") for p in pts]
    y = [p.get("amplitude_deg", abs(p.get("phi_deg", 0.0))) if b.get("kind") != "equilibrium" else p.get("phi_deg", 0.0) for p in pts]
    st = [bool(p.get("stable", False)) for p in pts]
    col = "C0" if b.get("kind") == "equilibrium" else "C3"
    for i in range(len(a) - 1):
        ax.plot(a[i:i+2], y[i:i+2], color=col, ls="-" if st[i] else "--", lw=1.5)
    if b.get("kind") != "equilibrium" and h is not None and sh is not None:
        # first-order band: the branch shifted in alpha by -+ sigma of the Hopf alpha
        ax.fill_betweenx(y, [x - sh for x in a], [x + sh for x in a], color="C3", alpha=0.2, lw=0)
if h is not None:
    ax.axvspan(h - (sh or 0), h + (sh or 0), color="C1", alpha=0.3, label="Hopf alpha +- sigma = %.3f +- %.3f deg" % (h, sh or 0))
aa, am, sa = u.get("amplitude_alpha_deg"), u.get("amplitude_deg"), u.get("amplitude_sigma_deg")
if am is not None:
    ax.errorbar([aa], [am], yerr=[sa or 0], fmt="ko", capsize=4, label="cycle amplitude %.3f +- %.3f deg at alpha %g" % (am, sa or 0, aa))
ax.set_xlabel("alpha (deg)"); ax.set_ylabel("phi (equilibria), cycle amplitude (deg)")
ax.set_title("Bifurcation diagram with 1-sigma uncertainty (stable solid, unstable dashed)")
ax.legend(fontsize=8, loc="upper left"); ax.grid(alpha=0.3)
fig.tight_layout(); fig.savefig(out, dpi=90)
)PY";

bool run_python(const fs::path& script, const std::vector<std::string>& args, std::ostream& warn) {
  std::string cmd = "MPLBACKEND=Agg '" + plot_python() + "' '" + script.string() + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " > '" + (script.parent_path() / "plot.log").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) warn << "wingrock: warning: run: plot script " << script << " failed (see plot.log)\n";
  return rc == 0;
}

}  // namespace

CLI::App* add_run_command(CLI::App& app, RunSettings& s) {
  CLI::App* cmd = app.add_subcommand("run", "the pipeline: store -> derivatives -> identification -> bifurcation with "
                                            "uncertainty -> ROM predictions -> cross-check -> report.html");
  cmd->add_option("PIPELINE", s.pipeline_file, "pipeline file (TOML, docs/pipeline-file.md)");
  cmd->add_option("--json", s.json, "headline numbers (JSON)");
  cmd->add_flag("--force", s.force, "rerun every stage (ignore the cache)");
  cmd->add_option("--campaign", s.campaign,
                  "run this campaign file first (the CFD; resumable, complete cases skipped) and use its store "
                  "instead of the pipeline file's input");
  cmd->add_flag("--list-options", s.list_options, "print the pipeline-file reference (Markdown) and exit");
  return cmd;
}

int run_run(const RunSettings& rs, const CommandContext& ctx) {
  if (rs.list_options) {
    ctx.out << pipeline_options_markdown();
    return kExitSuccess;
  }
  if (rs.pipeline_file.empty()) throw UsageError("run: PIPELINE is required (or --list-options)");
  PipelineSettings p;
  try {
    p = load_pipeline_file(rs.pipeline_file, rs.campaign);
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
  const fs::path root = p.report_dir;
  fs::create_directories(root);
  std::ostringstream quiet_out;  // the chained commands' own stdout goes to each stage's log.txt
  const CommandContext sub{quiet_out, ctx.err, true, ctx.command_line};
  const std::string version = WINGROCK_VERSION;
  auto log_to = [&](const fs::path& dir) {
    std::ofstream(dir / "log.txt", std::ios::app) << quiet_out.str();
    quiet_out.str("");
  };
  auto check = [&](int rc, const std::string& what) {
    if (rc != 0) throw std::runtime_error("run: stage " + what + " failed (exit " + std::to_string(rc) + ")");
  };
  std::vector<Stage> stages;

  // 0. campaign (optional) -> store
  std::string store = p.store;
  if (!p.campaign.empty()) {
    if (!fs::exists(p.campaign)) throw UsageError(p.source + ": key 'input.campaign': file '" + p.campaign + "' not found");
    const fs::path cdir = root / "stages" / "campaign";
    CampaignSettings cs;
    cs.campaign_file = p.campaign;
    cs.out = cdir.string();
    check(run_campaign_command(cs, sub), "campaign");  // skips complete cases itself
    store = (cdir / "campaign.h5").string();
  }
  if (!fs::exists(store)) throw UsageError(p.source + ": key 'input.store': file '" + store + "' not found");
  datasets::Campaign campaign;
  try {
    campaign = datasets::read_campaign(store);
  } catch (const std::exception& e) {
    throw UsageError(p.source + ": key 'input.store': " + e.what());
  }
  const std::string store_fp = Fingerprint().add(read_text(store)).hex();

  // 1. derivatives
  const std::string fp_der = Fingerprint().add("derivatives").add(version).add(store_fp).add(p.plots ? "plots" : "").hex();
  stages.push_back(run_stage("derivatives", root, fp_der, rs.force, p.resolved_toml, ctx, [&](const fs::path& dir) {
    DerivativesSettings d;
    d.campaign = store;
    d.out = dir.string();
    d.plots = p.plots;
    check(run_derivatives(d, sub), "derivatives");
    log_to(dir);
  }));

  // 2. identification
  // The free releases are what the ROM is checked against: held out of the fit unless asked for.
  const bool hold_free = !p.fit_free && std::any_of(campaign.records.begin(), campaign.records.end(), [](const auto& r) {
    return r.kind == datasets::RecordKind::free;
  });
  const std::string fp_id =
      Fingerprint().add("identify").add(version).add(fp_der).add(p.family).add(hold_free ? "hold free" : "").hex();
  stages.push_back(run_stage("identify", root, fp_id, rs.force, p.resolved_toml, ctx, [&](const fs::path& dir) {
    IdentifySettings s;
    s.campaign = store;
    s.model = p.family;
    if (hold_free) s.holdout = {"kind=free"};
    s.out = (dir / "model.toml").string();
    s.json = (dir / "identify.json").string();
    check(run_identify(s, sub), "identify");
    log_to(dir);
  }));
  const fs::path model = stages.back().dir / "model.toml";

  // 3. bifurcation + uncertainty
  const std::string fp_bif = Fingerprint().add("bifurcate").add(version).add(fp_id).add(p.from_deg).add(p.to_deg)
                                 .add(p.amplitude_alpha_deg).add(p.cycles ? "cycles" : "").add(p.fd_relative_step)
                                 .add(static_cast<double>(p.monte_carlo)).add(static_cast<double>(p.seed))
                                 .add(p.plots ? "plots" : "").hex();
  stages.push_back(run_stage("bifurcate", root, fp_bif, rs.force, p.resolved_toml, ctx, [&](const fs::path& dir) {
    BifurcateSettings b;
    b.model = model.string();
    b.from = p.from_deg;
    b.to = p.to_deg;
    b.cycles = p.cycles;
    b.plots = p.plots;
    b.out = dir.string();
    check(run_bifurcate(b, sub), "bifurcate");
    log_to(dir);
    json u;
    u["amplitude_alpha_deg"] = p.amplitude_alpha_deg;
    try {
      UncertaintyOptions o;
      o.from_deg = p.from_deg;
      o.to_deg = p.to_deg;
      o.amplitude_alpha_deg = p.amplitude_alpha_deg;
      o.fd_relative_step = p.fd_relative_step;
      o.monte_carlo = p.monte_carlo;
      o.seed = p.seed;
      const UncertaintyResult r = propagate_uncertainty(read_text(model), model.string(), o);
      u["hopf_alpha_deg"] = r.hopf_deg;
      u["hopf_sigma_deg"] = r.hopf_sigma_deg;
      u["amplitude_deg"] = r.amplitude_deg;
      u["amplitude_sigma_deg"] = r.amplitude_sigma_deg;
      u["parameters"] = r.parameter_labels;
      u["hopf_gradient"] = r.hopf_gradient;
      u["amplitude_gradient"] = r.amplitude_gradient;
      u["monte_carlo"] = {{"samples", r.mc_samples}, {"hopf_mean_deg", r.mc_hopf_mean}, {"hopf_std_deg", r.mc_hopf_std},
                          {"amplitude_mean_deg", r.mc_amplitude_mean}, {"amplitude_std_deg", r.mc_amplitude_std},
                          {"projected_onto_bounds", r.mc_projected}};
      u["method"] = "linearised: central differences, step " + format_number(p.fd_relative_step) +
                    " standard errors; sigma^2 = g^T Sigma g";
    } catch (const std::exception& e) {
      u["error"] = e.what();
      ctx.err << "wingrock: warning: run: no uncertainty: " << e.what() << "\n";
    }
    write_text_atomically(dir / "uncertainty.json", dump_json(u));
    if (p.plots) {
      write_text_atomically(dir / "band.py", kBandScript);
      run_python(dir / "band.py", {(dir / "summary.json").string(), (dir / "uncertainty.json").string(),
                                   (dir / "bifurcation_uncertainty.png").string()}, ctx.err);
    }
  }));
  const fs::path bif_dir = stages.back().dir;

  // 4. predictions and basins
  std::vector<std::pair<double, double>> conditions;  // (alpha, phi0) deg
  json cfd = json::array();
  for (const auto& r : campaign.records)
    if (r.kind == datasets::RecordKind::free && r.has_column("phi") && r.has_column("t") && r.size() > 3) {
      cfd.push_back(analyse_free_record(r));
      conditions.emplace_back(cfd.back()["alpha_deg"].get<double>(), cfd.back()["phi0_deg"].get<double>());
    }
  if (!p.predict_alpha_deg.empty()) {
    conditions.clear();
    for (std::size_t i = 0; i < p.predict_alpha_deg.size(); ++i)
      conditions.emplace_back(p.predict_alpha_deg[i], p.predict_phi0_deg[i]);
  }
  if (conditions.empty()) conditions.emplace_back(p.amplitude_alpha_deg, 5.0);
  Fingerprint fpp;
  fpp.add("predict").add(version).add(fp_bif).add(p.predict_duration).add(p.basins_duration)
      .add(static_cast<double>(p.basins_grid)).add(p.basins_phi0_max).add(p.basins_p0_max).add(p.plots ? "plots" : "");
  for (const auto& c : conditions) fpp.add(c.first).add(c.second);
  for (double a : p.basins_alpha_deg) fpp.add(a);
  auto prediction_name = [](const std::pair<double, double>& c) { return "free_a" + tag(c.first) + "_phi" + tag(c.second); };
  stages.push_back(run_stage("predict", root, fpp.hex(), rs.force, p.resolved_toml, ctx, [&](const fs::path& dir) {
    for (const auto& c : conditions) {
      SimulateSettings s;
      s.model = model.string();
      s.alpha_deg = c.first;
      s.phi0_deg = c.second;
      s.duration = p.predict_duration;
      s.plots = p.plots;
      s.out = (dir / prediction_name(c)).string();
      check(run_simulate(s, sub), "predict (simulate " + prediction_name(c) + ")");
    }
    for (double a : p.basins_alpha_deg) {
      BasinsSettings b;
      b.model = model.string();
      b.alpha_deg = a;
      const std::string n = std::to_string(p.basins_grid);
      b.phi0 = format_number(-p.basins_phi0_max) + ":" + format_number(p.basins_phi0_max) + ":" + n;
      b.p0 = format_number(-p.basins_p0_max) + ":" + format_number(p.basins_p0_max) + ":" + n;
      b.duration = p.basins_duration;
      b.plots = p.plots;
      b.out = (dir / ("basins_a" + tag(a))).string();
      check(run_basins(b, sub), "predict (basins at alpha " + format_number(a) + ")");
    }
    log_to(dir);
  }));
  const fs::path pred_dir = stages.back().dir;

  // 5. cross-check + report (cheap: always rebuilt from the stage files; its inputs are fingerprinted above)
  const json uncertainty = read_json(bif_dir / "uncertainty.json");
  const json bif_summary = read_json(bif_dir / "summary.json");
  json predictions = json::array();
  for (const auto& c : conditions) {
    const json s = read_json(pred_dir / prediction_name(c) / "summary.json");
    predictions.push_back({{"name", prediction_name(c)}, {"alpha_deg", c.first}, {"phi0_deg", c.second},
                           {"amplitude_deg", jnum(s, "amplitude_deg")}, {"frequency_hz", jnum(s, "frequency_hz")},
                           {"integration_s", jnum(s, "integration_s")}, {"duration_s", jnum(s, "duration_s")},
                           {"attractor", s.value("attractor", std::string("?"))}});
  }
  // The CFD limit cycles from the releases' growth per cycle, against the ROM's settled attractors.
  // The ROM onset: the uncertainty stage's Hopf alpha (the first loss of stability of the equilibrium through
  // phi = 0); when that stage failed, the lowest Hopf point of an equilibrium branch of the diagram.
  double onset = jnum(uncertainty, "hopf_alpha_deg");
  if (!std::isfinite(onset))
    for (const auto& sp : bif_summary.value("special_points", json::array()))
      if (sp.value("type", std::string()) == "hopf" && sp.value("branch_kind", std::string()) == "equilibrium" &&
          (!std::isfinite(onset) || jnum(sp, "alpha") < onset))
        onset = jnum(sp, "alpha");
  json cross{{"cycles", cfd_limit_cycles(campaign)}};
  cross["comparison"] = compare_with_rom(cross["cycles"], predictions, onset);
  write_text_atomically(root / "cross_check.json", dump_json(cross));
  if (p.plots && !cross["cycles"].empty()) {
    write_text_atomically(root / "cfd_growth.py", kGrowthPlotScript);
    run_python(root / "cfd_growth.py", {(root / "cross_check.json").string(), (root / "cfd_growth.png").string()}, ctx.err);
  }
  json hopf_points = json::array();
  for (const auto& sp : bif_summary.value("special_points", json::array()))
    if (sp.value("type", std::string()) == "hopf") hopf_points.push_back(sp);

  ReportInput in;
  in.title = "wingrock pipeline report: " + (campaign.description.empty() ? store : campaign.description);
  in.pipeline_source = p.source;
  in.resolved_pipeline = p.resolved_toml;
  in.store = store;
  in.store_fingerprint = store_fp;
  in.command_line = ctx.command_line;
  in.version = version;
  in.campaign_source = campaign.source;
  in.campaign_citation = campaign.citation;
  in.family = p.family;
  in.uncertainty = uncertainty;
  in.hopf_points = hopf_points;
  in.predictions = predictions;
  in.cfd_free = cfd;
  in.cross_check = cross;
  in.free_records_held_out = hold_free;
  for (const auto& s : stages) in.stages.push_back({s.name, s.cached ? "cached" : "ran", s.fingerprint});
  if (!p.reference.empty()) {
    if (!fs::exists(p.reference)) throw UsageError(p.source + ": key 'reference.file': file '" + p.reference + "' not found");
    in.reference_file = p.reference;
    in.reference_text = read_text(p.reference);
  }
  const fs::path der_dir = root / "stages" / "derivatives";
  in.figures = {
      {"Static rolling moment Cl(phi) per alpha (seed 002 Fig. 5 analogue)", der_dir / "static_curves.png"},
      {"In-phase and out-of-phase roll derivatives vs alpha (seed 002 Fig. 6 analogue)", der_dir / "derivatives_vs_alpha.png"},
      {"Forced-oscillation Cl-phi loops", der_dir / "forced_loops.png"},
      {"Bifurcation diagram of the identified model (wingrock bifurcate)", bif_dir / "bifurcation_diagram.png"},
      {"Bifurcation diagram with the 1-sigma uncertainty band", bif_dir / "bifurcation_uncertainty.png"},
  };
  for (const auto& c : conditions)
    in.figures.push_back({"ROM free-to-roll time history, alpha " + format_number(c.first) + " deg, phi0 " +
                              format_number(c.second) + " deg (seed 002 Figs. 10-19 analogue)",
                          pred_dir / prediction_name(c) / "time_history.png"});
  if (!cross["cycles"].empty())
    in.figures.push_back({"Coupled-CFD releases: growth per cycle vs amplitude, the CFD limit cycles and the ROM's",
                          root / "cfd_growth.png"});
  for (double a : p.basins_alpha_deg)
    in.figures.push_back({"Basins of attraction, alpha " + format_number(a) + " deg", pred_dir / ("basins_a" + tag(a)) / "basins.png"});
  const ReportOutput report = write_report(in, root / "report.html");

  json summary;
  summary["command"] = "run";
  summary["command_line"] = ctx.command_line;
  summary["wingrock_version"] = version;
  summary["pipeline"] = p.source;
  summary["store"] = store;
  summary["family"] = p.family;
  summary["hopf_alpha_deg"] = jnum(uncertainty, "hopf_alpha_deg");
  summary["hopf_sigma_deg"] = jnum(uncertainty, "hopf_sigma_deg");
  summary["amplitude_alpha_deg"] = p.amplitude_alpha_deg;
  summary["amplitude_deg"] = jnum(uncertainty, "amplitude_deg");
  summary["amplitude_sigma_deg"] = jnum(uncertainty, "amplitude_sigma_deg");
  if (uncertainty.contains("monte_carlo")) summary["monte_carlo"] = uncertainty["monte_carlo"];
  summary["hopf_points"] = hopf_points;
  summary["predictions"] = predictions;
  summary["cfd_free_records"] = cfd;
  summary["cfd_limit_cycles"] = cross["cycles"];
  summary["cfd_cross_check"] = cross["comparison"];
  json st = json::array();
  for (const auto& s : stages) st.push_back({{"name", s.name}, {"status", s.cached ? "cached" : "ran"}, {"fingerprint", s.fingerprint}});
  summary["stages"] = st;
  summary["report"] = (root / "report.html").string();
  summary["figures_embedded"] = report.figures_embedded;
  summary["figures_missing"] = report.figures_missing;
  summary["resolved_pipeline"] = p.resolved_toml;
  const std::string text = dump_json(summary);
  write_text_atomically(root / "summary.json", text);
  if (!rs.json.empty()) write_text_atomically(rs.json, text);

  ctx.out << "wingrock run: " << p.source << "\n";
  for (const auto& s : stages) ctx.out << "  stage " << std::left << std::setw(12) << s.name << (s.cached ? "cached" : "ran") << "\n";
  ctx.out << "  Hopf alpha = " << format_number(summary["hopf_alpha_deg"].is_number() ? summary["hopf_alpha_deg"].get<double>() : kNaN)
          << " +- " << format_number(summary["hopf_sigma_deg"].is_number() ? summary["hopf_sigma_deg"].get<double>() : kNaN)
          << " deg; cycle amplitude at alpha " << format_number(p.amplitude_alpha_deg) << " = "
          << format_number(summary["amplitude_deg"].is_number() ? summary["amplitude_deg"].get<double>() : kNaN) << " +- "
          << format_number(summary["amplitude_sigma_deg"].is_number() ? summary["amplitude_sigma_deg"].get<double>() : kNaN) << " deg\n";
  ctx.out << cross_check_headline(cross["comparison"]);
  ctx.out << "  report " << (root / "report.html").string() << " (" << report.figures_embedded << " figures embedded, "
          << report.figures_missing << " missing)\n";
  return kExitSuccess;
}

}  // namespace wingrock::cli
