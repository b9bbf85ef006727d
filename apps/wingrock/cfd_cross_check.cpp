#include "wingrock/cfd_cross_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "wingrock/identification/free_roll_growth.hpp"

namespace wingrock::cli {

using nlohmann::json;
namespace wid = wingrock::identification;

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double get(const json& j, const char* key) { return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN; }

}  // namespace

double release_angle_deg(const datasets::Record& r) {
  // A wingrock run stores its resolved case: the free-roll node's theta0_deg is the release angle itself
  // (the history starts one time step after the release).
  if (!r.provenance.case_toml.empty()) {
    try {
      const toml::table t = toml::parse(std::string_view(r.provenance.case_toml), std::string_view("<case>"));
      if (const toml::table* motion = t["motion"].as_table())
        for (const auto& [name, node] : *motion)
          if (const toml::table* m = node.as_table(); m && (*m)["law"].value_or(std::string()) == "free_roll")
            if (const auto theta0 = (*m)["theta0_deg"].value<double>()) return *theta0;
    } catch (const toml::parse_error&) {
      // not a readable case: fall back to the history
    }
  }
  return std::round(r.column("phi").front() * kDegPerRad * 1e6) / 1e6;
}

json cfd_limit_cycles(const datasets::Campaign& store) {
  // alpha (deg, rounded to 1e-6) -> the pairs of its releases, in store order.
  std::map<long long, std::vector<const datasets::Record*>> by_alpha;
  for (const datasets::Record& r : store.records)
    if (r.kind == datasets::RecordKind::free && r.has_column("t") && r.has_column("phi") && r.size() >= 3)
      by_alpha[std::llround(r.conditions.alpha * kDegPerRad * 1e6)].push_back(&r);
  json out = json::array();
  for (const auto& [key, records] : by_alpha) {
    std::vector<wid::GrowthPair> pooled;
    json pairs = json::array(), names = json::array(), releases = json::array();
    for (const datasets::Record* r : records) {
      const auto& t = r->column("t");
      releases.push_back({{"record", r->name}, {"phi0_deg", release_angle_deg(*r)},
                          {"duration_s", t.back() - t.front() + (t.size() > 1 ? t[1] - t[0] : 0.0)},
                          {"compute_seconds", number(r->provenance.compute_seconds)}});
      std::vector<double> phi_deg = r->column("phi");
      for (double& v : phi_deg) v *= kDegPerRad;
      const wid::FreeRollGrowth g = wid::free_roll_growth(r->column("t"), phi_deg, true);
      names.push_back(r->name);
      for (const wid::GrowthPair& p : g.pairs) {
        pooled.push_back(p);
        pairs.push_back({{"record", r->name}, {"t_s", p.t}, {"amplitude_deg", p.amplitude},
                         {"growth_per_cycle", p.growth}, {"period_s", p.period}});
      }
    }
    if (pooled.size() < 2) continue;
    const wid::LimitCycleEstimate e = wid::estimate_limit_cycle(pooled);
    json row{{"alpha_deg", static_cast<double>(key) * 1e-6}, {"records", names}, {"releases", releases}, {"pairs", pairs},
             {"verdict", e.verdict}, {"equilibrium", e.growth_at_min > 0.0 ? "grows" : "decays"},
             {"degree", e.degree}, {"samples", e.samples}, {"growth_residual_rms", e.residual_rms},
             {"amplitude_min_deg", e.amplitude_min}, {"amplitude_max_deg", e.amplitude_max},
             {"growth_at_min", e.growth_at_min}, {"growth_at_max", e.growth_at_max}};
    // The stable cycle (the largest, when several) is the one a release settles on.
    const wid::LimitCycleCrossing* cycle = nullptr;
    json crossings = json::array();
    for (const wid::LimitCycleCrossing& x : e.crossings) {
      crossings.push_back({{"amplitude_deg", x.amplitude.value}, {"amplitude_sigma_deg", number(x.amplitude.std)},
                           {"period_s", x.period.value}, {"stable", x.stable}});
      if (x.stable) cycle = &x;
    }
    row["crossings"] = crossings;
    row["amplitude_deg"] = cycle ? number(cycle->amplitude.value) : json(nullptr);
    row["amplitude_sigma_deg"] = cycle ? number(cycle->amplitude.std) : json(nullptr);
    row["period_s"] = cycle ? number(cycle->period.value) : json(nullptr);
    row["period_sigma_s"] = cycle ? number(cycle->period.std) : json(nullptr);
    row["frequency_hz"] = cycle && cycle->period.value > 0.0 ? number(1.0 / cycle->period.value) : json(nullptr);
    out.push_back(row);
  }
  return out;
}

json compare_with_rom(const json& cycles, const json& predictions, double onset_alpha_deg, const CrossCheckTolerances& tol) {
  json rows = json::array();
  json below = json::array(), above = json::array(), speed = json::array();
  bool bracketed = std::isfinite(onset_alpha_deg);
  for (const json& c : cycles) {
    const double alpha = get(c, "alpha_deg"), cfd_amp = get(c, "amplitude_deg"), cfd_freq = get(c, "frequency_hz");
    json row{{"alpha_deg", alpha}, {"cfd_verdict", c.value("verdict", std::string())},
             {"cfd_equilibrium", c.value("equilibrium", std::string())}, {"cfd_amplitude_deg", number(cfd_amp)},
             {"cfd_amplitude_sigma_deg", c.contains("amplitude_sigma_deg") ? c["amplitude_sigma_deg"] : json(nullptr)},
             {"cfd_frequency_hz", number(cfd_freq)}};
    // The ROM's limit cycles at this alpha; the one closest to the CFD cycle is its prediction.
    const json* best = nullptr;
    json rom = json::array();
    for (const json& p : predictions) {
      if (std::abs(get(p, "alpha_deg") - alpha) > 1e-6) continue;
      rom.push_back({{"phi0_deg", p["phi0_deg"]}, {"attractor", p.value("attractor", std::string())},
                     {"amplitude_deg", p["amplitude_deg"]}, {"frequency_hz", p["frequency_hz"]}});
      if (p.value("attractor", std::string()) != "limit_cycle") continue;
      if (!best || (std::isfinite(cfd_amp) && std::abs(get(p, "amplitude_deg") - cfd_amp) <
                                                   std::abs(get(*best, "amplitude_deg") - cfd_amp)))
        best = &p;
    }
    row["rom_releases"] = rom;
    const double rom_amp = best ? get(*best, "amplitude_deg") : kNaN, rom_freq = best ? get(*best, "frequency_hz") : kNaN;
    row["rom_amplitude_deg"] = number(rom_amp);
    row["rom_frequency_hz"] = number(rom_freq);
    if (std::isfinite(cfd_amp)) {
      const double ea = std::isfinite(rom_amp) ? std::abs(rom_amp - cfd_amp) / cfd_amp : kNaN;
      const double ef = std::isfinite(rom_freq) && std::isfinite(cfd_freq) ? std::abs(rom_freq - cfd_freq) / cfd_freq : kNaN;
      row["amplitude_error"] = number(ea);
      row["frequency_error"] = number(ef);
      row["amplitude_within"] = std::isfinite(ea) && ea <= tol.amplitude;
      row["frequency_within"] = std::isfinite(ef) && ef <= tol.frequency;
    }
    const bool grows = c.value("equilibrium", std::string()) == "grows";
    if (std::isfinite(onset_alpha_deg)) {
      (alpha < onset_alpha_deg ? below : above).push_back({{"alpha_deg", alpha}, {"cfd_equilibrium", grows ? "grows" : "decays"}});
      if ((alpha < onset_alpha_deg) == grows) bracketed = false;
    }
    rows.push_back(row);
    // The ROM against each CFD release it replaces: both costs, and their ratio per simulated second.
    for (const json& rel : c.value("releases", json::array())) {
      const double cfd_s = get(rel, "compute_seconds"), cfd_T = get(rel, "duration_s");
      for (const json& p : predictions) {
        if (std::abs(get(p, "alpha_deg") - alpha) > 1e-6 || std::abs(get(p, "phi0_deg") - get(rel, "phi0_deg")) > 1e-3) continue;
        const double rom_s = get(p, "integration_s"), rom_T = get(p, "duration_s");
        speed.push_back({{"record", rel["record"]}, {"alpha_deg", alpha}, {"phi0_deg", rel["phi0_deg"]},
                         {"cfd_seconds", number(cfd_s)}, {"cfd_duration_s", number(cfd_T)}, {"rom_seconds", number(rom_s)},
                         {"rom_duration_s", number(rom_T)},
                         {"ratio_per_simulated_second", number((cfd_s / cfd_T) / (rom_s / rom_T))}});
        break;
      }
    }
  }
  json onset{{"rom_onset_alpha_deg", number(onset_alpha_deg)}, {"cfd_below", below}, {"cfd_above", above},
             {"bracketed", bracketed && !below.empty() && !above.empty()}};
  return json{{"rows", rows}, {"onset", onset}, {"speed", speed},
              {"tolerances", {{"amplitude", tol.amplitude}, {"frequency", tol.frequency}}}};
}

std::string cross_check_headline(const json& cmp) {
  auto fmt = [](double v, int digits) {
    if (!std::isfinite(v)) return std::string("?");
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return std::string(b);
  };
  auto pct = [&](double rom, double cfd) { return (rom >= cfd ? "+" : "") + fmt(100.0 * (rom - cfd) / cfd, 1) + " %"; };
  std::string out;
  for (const json& r : cmp.value("rows", json::array())) {
    const double a = get(r, "alpha_deg"), ca = get(r, "cfd_amplitude_deg"), cf = get(r, "cfd_frequency_hz");
    const double ra = get(r, "rom_amplitude_deg"), rf = get(r, "rom_frequency_hz");
    out += "  CFD alpha " + fmt(a, 1) + " deg: ";
    if (std::isfinite(ca)) {
      out += "limit cycle " + fmt(ca, 2) + " +- " + fmt(get(r, "cfd_amplitude_sigma_deg"), 2) + " deg, " + fmt(cf, 3) + " Hz";
      out += std::isfinite(ra) ? "; ROM " + fmt(ra, 2) + " deg (" + pct(ra, ca) + "), " + fmt(rf, 3) + " Hz (" + pct(rf, cf) + ")"
                               : "; ROM: no limit cycle";
    } else {
      out += "equilibrium " + r.value("cfd_equilibrium", std::string("?")) + " (" + r.value("cfd_verdict", std::string("?")) +
             " over the released amplitudes)";
      out += std::isfinite(ra) ? "; ROM limit cycle " + fmt(ra, 2) + " deg, " + fmt(rf, 3) + " Hz" : "; ROM: no limit cycle";
    }
    out += "\n";
  }
  const json on = cmp.value("onset", json::object());
  auto alphas = [&](const char* key) {
    std::string s;
    for (const json& x : on.value(key, json::array()))
      s += (s.empty() ? "" : ", ") + fmt(get(x, "alpha_deg"), 1) + " " + x.value("cfd_equilibrium", std::string("?"));
    return s.empty() ? std::string("none") : s;
  };
  out += "  onset: ROM Hopf alpha " + fmt(get(on, "rom_onset_alpha_deg"), 2) + " deg; CFD below: " + alphas("cfd_below") +
         "; above: " + alphas("cfd_above") + (on.value("bracketed", false) ? " -> bracketed" : " -> not bracketed") + "\n";
  double lo = kNaN, hi = kNaN;
  for (const json& sp : cmp.value("speed", json::array())) {
    const double v = get(sp, "ratio_per_simulated_second");
    if (!std::isfinite(v)) continue;
    lo = std::isfinite(lo) ? std::min(lo, v) : v;
    hi = std::isfinite(hi) ? std::max(hi, v) : v;
  }
  if (std::isfinite(lo)) {
    char b[160];
    std::snprintf(b, sizeof b, "  speed: the ROM release is %.2g to %.2g times faster than the CFD per simulated second\n", lo, hi);
    out += b;
  } else if (!cmp.value("rows", json::array()).empty()) {
    out += "  speed: no ratio (the store's releases carry no compute time, or no ROM release matches one)\n";
  }
  return out;
}

const char* const kGrowthPlotScript = R"PY(
import json, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d = json.load(open(sys.argv[1])); out = sys.argv[2]
cycles = d["cycles"]; rows = {round(r["alpha_deg"], 6): r for r in d["comparison"]["rows"]}
fig, ax = plt.subplots(figsize=(7.5, 4.8))
for k, c in enumerate(cycles):
    col = "C%d" % k
    a = [p["amplitude_deg"] for p in c["pairs"]]; g = [100.0 * p["growth_per_cycle"] for p in c["pairs"]]
    ax.plot(a, g, "o", color=col, ms=4, label="CFD alpha %g deg (%s)" % (c["alpha_deg"], c["verdict"]))
    if c.get("amplitude_deg") is not None:
        s = c.get("amplitude_sigma_deg") or 0.0
        ax.errorbar([c["amplitude_deg"]], [0.0], xerr=[s], fmt="s", color=col, mfc="white", capsize=3)
    r = rows.get(round(c["alpha_deg"], 6))
    if r and r.get("rom_amplitude_deg") is not None:
        ax.axvline(r["rom_amplitude_deg"], color=col, ls="--", lw=1)
ax.axhline(0.0, color="k", lw=0.8)
ax.set_xlabel("amplitude (deg)"); ax.set_ylabel("growth per cycle (%)")
ax.set_title("Coupled-CFD releases: growth per cycle vs amplitude\n(squares: CFD limit cycle +- sigma; dashed: ROM limit cycle)")
ax.grid(alpha=0.3); ax.legend(fontsize=8)
fig.tight_layout(); fig.savefig(out, dpi=110)
)PY";

}  // namespace wingrock::cli
