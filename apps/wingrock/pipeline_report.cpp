#include "wingrock/pipeline_report.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "wingrock/model_setup.hpp"
#include "wingrock/output_files.hpp"

namespace wingrock::cli {
namespace {

std::string num(const nlohmann::json& j, const char* key, int digits = 4) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "&ndash;";
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) return "&ndash;";
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::string str(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? html_escape(j[key].get<std::string>()) : "&ndash;";
}

}  // namespace

std::string base64_encode(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

ReportOutput write_report(const ReportInput& in, const std::filesystem::path& html) {
  ReportOutput r;
  std::ostringstream h;
  const auto& u = in.uncertainty;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(in.title)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1000px;margin:auto;padding:1em}"
       "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #aaa;padding:3px 8px;text-align:right}"
       "th{background:#eee}td.l{text-align:left}figure{margin:1.5em 0}img{max-width:100%;border:1px solid #ccc}"
       "pre{background:#f6f6f6;padding:.5em;overflow-x:auto;font-size:85%}.note{color:#a33}</style></head><body>\n";
  h << "<h1>" << html_escape(in.title) << "</h1>\n";
  h << "<p>Model family <b>" << html_escape(in.family) << "</b> identified from <code>" << html_escape(in.store)
    << "</code> (source: " << html_escape(in.campaign_source.empty() ? "not stated" : in.campaign_source) << ")."
    << (in.campaign_citation.empty() ? "" : " Store citation: " + html_escape(in.campaign_citation)) << "</p>\n";

  h << "<h2>Headline numbers</h2>\n<table><tr><th>quantity</th><th>value</th><th>1 sigma (linearised)</th>"
       "<th>Monte-Carlo mean</th><th>Monte-Carlo std</th></tr>\n";
  const bool sampled = u.contains("monte_carlo") && u["monte_carlo"].value("samples", 0) > 0;
  const nlohmann::json mc = sampled ? u["monte_carlo"] : nlohmann::json::object();  // not sampled: dashes
  h << "<tr><td class=l>Hopf alpha of phi = 0 (deg)</td><td>" << num(u, "hopf_alpha_deg", 6) << "</td><td>"
    << num(u, "hopf_sigma_deg", 3) << "</td><td>" << num(mc, "hopf_mean_deg", 6) << "</td><td>" << num(mc, "hopf_std_deg", 3)
    << "</td></tr>\n";
  h << "<tr><td class=l>limit-cycle amplitude at alpha " << num(u, "amplitude_alpha_deg") << " deg (deg)</td><td>"
    << num(u, "amplitude_deg", 6) << "</td><td>" << num(u, "amplitude_sigma_deg", 3) << "</td><td>"
    << num(mc, "amplitude_mean_deg", 6) << "</td><td>" << num(mc, "amplitude_std_deg", 3) << "</td></tr></table>\n";
  h << "<p>Uncertainty: " << str(u, "method") << "; Monte-Carlo samples: " << num(mc, "samples") << ".</p>\n";
  if (u.contains("error")) h << "<p class=note>No uncertainty: " << str(u, "error") << "</p>\n";
  h << "<h3>Special points (wingrock bifurcate)</h3>\n<table><tr><th>type</th><th>alpha (deg)</th><th>phi (deg)</th>"
       "<th>criticality</th><th>frequency (Hz)</th></tr>\n";
  for (const auto& sp : in.hopf_points)
    h << "<tr><td class=l>" << str(sp, "type") << "</td><td>" << num(sp, "alpha", 7) << "</td><td>" << num(sp, "phi_deg")
      << "</td><td class=l>" << str(sp, "criticality") << "</td><td>" << num(sp, "frequency_hz") << "</td></tr>\n";
  h << "</table>\n";

  h << "<h2>Cross-check: ROM vs coupled CFD free-to-roll vs reference</h2>\n";
  h << "<table><tr><th>condition</th><th>ROM amplitude (deg)</th><th>ROM frequency (Hz)</th><th>ROM attractor</th>"
       "<th>CFD record</th><th>CFD amplitude (deg)</th><th>CFD frequency (Hz)</th><th>CFD attractor</th></tr>\n";
  for (const auto& p : in.predictions) {
    const nlohmann::json* match = nullptr;
    for (const auto& c : in.cfd_free)
      if (std::abs(c["alpha_deg"].get<double>() - p["alpha_deg"].get<double>()) < 1e-6 &&
          std::abs(c["phi0_deg"].get<double>() - p["phi0_deg"].get<double>()) < 1e-3)
        match = &c;
    h << "<tr><td class=l>alpha " << num(p, "alpha_deg") << ", phi0 " << num(p, "phi0_deg") << "</td><td>"
      << num(p, "amplitude_deg") << "</td><td>" << num(p, "frequency_hz") << "</td><td class=l>" << str(p, "attractor") << "</td>";
    if (match)
      h << "<td class=l>" << str(*match, "record") << "</td><td>" << num(*match, "amplitude_deg") << "</td><td>"
        << num(*match, "frequency_hz") << "</td><td class=l>" << str(*match, "attractor") << "</td>";
    else
      h << "<td class=l colspan=4>no coupled-CFD free-to-roll record at this condition</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
  if (in.cfd_free.empty())
    h << "<p class=note>The store has no free-to-roll records (coupled CFD) yet: the ROM predictions above are not "
         "checked against CFD.</p>\n";
  if (in.cross_check.contains("comparison") && !in.cross_check["comparison"]["rows"].empty()) {
    const nlohmann::json& cmp = in.cross_check["comparison"];
    h << "<h3>Limit cycles: ROM vs the coupled-CFD releases</h3>\n<p>Each alpha's CFD releases are reduced together: the "
         "growth per cycle against amplitude from their extrema, fitted by a polynomial whose zero is the CFD limit cycle "
         "(sigma from the fit); the sign at the smallest amplitude says whether the equilibrium decays or grows. The ROM "
         "cycle is the settled attractor of the ROM released at the same conditions. "
      << (in.free_records_held_out ? "The releases were held out of the identification: the ROM was fitted to the static and "
                                     "forced records only, so this is an independent check. "
                                   : "The releases were fitted with the other records (identify.fit_free_records), so "
                                     "this check is not independent. ")
      << "Tolerances: amplitude "
      << num(cmp["tolerances"], "amplitude") << ", frequency " << num(cmp["tolerances"], "frequency") << " (relative).</p>\n";
    h << "<table><tr><th>alpha (deg)</th><th>CFD verdict</th><th>equilibrium</th><th>CFD amplitude (deg)</th><th>&plusmn;</th>"
         "<th>CFD frequency (Hz)</th><th>ROM amplitude (deg)</th><th>ROM frequency (Hz)</th><th>amplitude error</th>"
         "<th>frequency error</th></tr>\n";
    auto flag = [](const nlohmann::json& r, const char* key) {
      return r.contains(key) ? (r[key].get<bool>() ? " (within)" : " (OUTSIDE)") : "";
    };
    for (const auto& r : cmp["rows"])
      h << "<tr><td>" << num(r, "alpha_deg") << "</td><td class=l>" << str(r, "cfd_verdict") << "</td><td class=l>"
        << str(r, "cfd_equilibrium") << "</td><td>" << num(r, "cfd_amplitude_deg") << "</td><td>"
        << num(r, "cfd_amplitude_sigma_deg", 2) << "</td><td>" << num(r, "cfd_frequency_hz") << "</td><td>"
        << num(r, "rom_amplitude_deg") << "</td><td>" << num(r, "rom_frequency_hz") << "</td><td>"
        << num(r, "amplitude_error", 3) << flag(r, "amplitude_within") << "</td><td>" << num(r, "frequency_error", 3)
        << flag(r, "frequency_within") << "</td></tr>\n";
    h << "</table>\n";
    const nlohmann::json& on = cmp["onset"];
    h << "<p>Onset: the ROM's Hopf alpha " << num(on, "rom_onset_alpha_deg") << " deg is "
      << (on["bracketed"].get<bool>() ? "bracketed" : "NOT bracketed")
      << " by the CFD (every CFD alpha below it decays at small amplitude, every one above grows; CFD alphas below: "
      << on["cfd_below"].size() << ", above: " << on["cfd_above"].size() << ").</p>\n";
    if (cmp.contains("speed") && !cmp["speed"].empty()) {
      h << "<h3>Cost: the ROM release against the CFD release it replaces</h3>\n<table><tr><th>CFD record</th>"
           "<th>CFD wall (s)</th><th>CFD simulated (s)</th><th>ROM integration (s)</th><th>ROM simulated (s)</th>"
           "<th>ratio per simulated second</th></tr>\n";
      for (const auto& r : cmp["speed"])
        h << "<tr><td class=l>" << str(r, "record") << "</td><td>" << num(r, "cfd_seconds") << "</td><td>"
          << num(r, "cfd_duration_s") << "</td><td>" << num(r, "rom_seconds", 3) << "</td><td>" << num(r, "rom_duration_s")
          << "</td><td>" << num(r, "ratio_per_simulated_second", 3) << "</td></tr>\n";
      h << "</table>\n";
    }
  }

  if (!in.reference_text.empty()) {
    h << "<h3>Reference values (quoted from the source papers, not computed by wingrock)</h3>\n";
    h << "<p>From <code>" << html_escape(in.reference_file) << "</code>.</p>\n";
    h << "<table><tr><th>quantity</th><th>this pipeline</th><th>reference</th><th>source</th></tr>\n";
    try {
      const toml::table t = toml::parse(in.reference_text, in.reference_file);
      const auto res = t["delta80"]["results"];
      auto ref = [&](const char* key) {
        const auto v = res[key].value<double>();
        return v ? format_number(*v) : std::string("&ndash;");
      };
      h << "<tr><td class=l>Hopf (wing-rock onset) alpha (deg)</td><td>" << num(u, "hopf_alpha_deg") << " &plusmn; "
        << num(u, "hopf_sigma_deg", 2) << "</td><td>" << ref("hopf_onset_alpha_deg")
        << "</td><td class=l>seed 002, Sections 3.2-4 (out-of-phase derivative sign change)</td></tr>\n";
      std::string rom23 = "not predicted (add alpha 23 to predict.alpha)";
      for (const auto& p : in.predictions)
        if (std::abs(p["alpha_deg"].get<double>() - 23.0) < 1e-9) rom23 = num(p, "amplitude_deg");
      h << "<tr><td class=l>limit-cycle amplitude at alpha 23 deg (deg)</td><td>" << rom23 << "</td><td>"
        << ref("limit_cycle_amplitude_alpha23_deg") << "</td><td class=l>seed 002, Section 4 (\"approximately 40 degrees\")</td></tr>\n";
      h << "<tr><td class=l>subcritical Hopf alpha (deg)</td><td>&ndash;</td><td>" << ref("subcritical_hopf_alpha_deg")
        << "</td><td class=l>seed 002, Sections 3.2-4</td></tr>\n";
    } catch (const std::exception& e) {
      h << "<tr><td class=note colspan=4>reference file unreadable: " << html_escape(e.what()) << "</td></tr>\n";
    }
    h << "</table>\n<p>The reference values describe the seed 002 wind-tunnel/CFD wing; a store of another origin "
         "(e.g. synthetic data) is not expected to reproduce them.</p>\n";
  }

  h << "<h2>Figures</h2>\n";
  for (const auto& f : in.figures) {
    std::ifstream png(f.png, std::ios::binary);
    std::ostringstream bytes;
    if (png) bytes << png.rdbuf();
    h << "<figure>";
    if (png && !bytes.str().empty()) {
      h << "<img alt=\"" << html_escape(f.caption) << "\" src=\"data:image/png;base64," << base64_encode(bytes.str()) << "\">";
      ++r.figures_embedded;
    } else {
      h << "<p class=note>figure not available (" << html_escape(f.png.filename().string()) << " was not drawn)</p>";
      ++r.figures_missing;
    }
    h << "<figcaption>" << html_escape(f.caption) << "</figcaption></figure>\n";
  }

  h << "<h2>Provenance</h2>\n<table><tr><th>stage</th><th>status</th><th>input fingerprint (FNV-1a 64)</th></tr>\n";
  for (const auto& s : in.stages)
    h << "<tr><td class=l>" << html_escape(s.name) << "</td><td class=l>" << html_escape(s.status) << "</td><td class=l><code>"
      << html_escape(s.fingerprint) << "</code></td></tr>\n";
  h << "</table>\n<p>wingrock " << html_escape(in.version) << "; command: <code>" << html_escape(in.command_line)
    << "</code>; store fingerprint <code>" << html_escape(in.store_fingerprint) << "</code>.</p>\n";
  h << "<h3>Resolved pipeline file (" << html_escape(in.pipeline_source) << ")</h3>\n<pre>" << html_escape(in.resolved_pipeline)
    << "</pre>\n</body></html>\n";
  write_text_atomically(html, h.str());
  return r;
}

}  // namespace wingrock::cli
