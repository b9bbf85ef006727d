#include "wingrock/adaptive_campaign.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "wingrock/campaign_plan.hpp"
#include "wingrock/campaign_runner.hpp"
#include "wingrock/case_executor.hpp"
#include "wingrock/identify_command.hpp"
#include "wingrock/model_setup.hpp"
#include "wingrock/mpi_session.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/pipeline_uncertainty.hpp"
#include "wingrock/provenance.hpp"
#include "wingrock/rom/model_file.hpp"

namespace wingrock::cli {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fnv_hex(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

// A number as TOML / JSON text that reads back to the same double.
std::string exact(double v) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;  // shortest round-trip form
  std::string t(buffer, end);
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}
// Short form for names and messages ("25.75").
std::string short_text(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}
std::string name_tag(double v) {
  std::string s = short_text(v);
  for (char& c : s)
    if (c == '.') c = 'p';
    else if (c == '-') c = 'm';
  return s;
}
std::string toml_list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + exact(v[i]);
  return s + "]";
}
std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// The templates the generated sets copy (first static set, first forced set of the campaign file).
struct Templates {
  std::string static_base, forced_base;  // as the campaign file gives them (relative to it)
  std::vector<double> phi_deg;
  std::string node;
  std::vector<double> phi0_deg, amplitude_deg, frequency_Hz;
  double cycles = 2.0;
  std::int64_t steps_per_cycle = 100;
};

Templates read_templates(const ResolvedOptions& o, const fs::path& file) {
  (void)file;
  auto declared = [&](const std::string& key) { return campaign_options().find(key)->default_value; };
  Templates t;
  bool have_static = false, have_forced = false;
  for (const std::string& set : o.names_of("set.*.kind")) {
    const std::string key = "set." + set + ".";
    const std::string kind = o.string(key + "kind");
    const std::string base = o.has(key + "base_case") ? o.string(key + "base_case") : o.string("campaign.base_case");
    if (kind == "static" && !have_static) {
      have_static = true;
      t.static_base = base;
      t.phi_deg = o.numbers(key + "phi_deg");
    } else if (kind == "forced" && !have_forced) {
      have_forced = true;
      t.forced_base = base;
      t.node = o.has(key + "node") ? o.string(key + "node") : std::get<std::string>(declared(key + "node"));
      t.phi0_deg = o.numbers(key + "phi0_deg");
      t.amplitude_deg = o.numbers(key + "amplitude_deg");
      t.frequency_Hz = o.numbers(key + "frequency_Hz");
      t.cycles = o.has(key + "cycles") ? o.number(key + "cycles") : std::get<double>(declared(key + "cycles"));
      t.steps_per_cycle = o.has(key + "steps_per_cycle") ? o.integer(key + "steps_per_cycle")
                                                         : std::get<std::int64_t>(declared(key + "steps_per_cycle"));
    }
  }
  if (!have_static || !have_forced)
    throw UsageError(o.where("adaptive.target_sigma_deg") + ": key 'adaptive.target_sigma_deg': the adaptive mode needs "
                     "a static set and a forced set in the campaign (the lag fit needs both at every alpha; the "
                     "generated sets copy them)");
  return t;
}

// One alpha group of the fit as the decision rules see it.
struct Node {
  double alpha_deg = 0.0;
  double share = 0.0;                       // of sigma^2
  std::vector<double> frequency_variance;   // per candidate frequency, rule (b)
};

struct Evaluation {
  std::string fingerprint;
  double hopf_deg = kNaN, sigma_deg = kNaN;
  std::vector<Node> nodes;  // alpha increasing
  std::vector<double> frequencies_Hz;
  fs::path model;
};

json to_json(const Evaluation& e) {
  json nodes = json::array();
  for (const Node& n : e.nodes)
    nodes.push_back({{"alpha_deg", n.alpha_deg}, {"share_of_sigma2", n.share}, {"frequency_variance", n.frequency_variance}});
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return json{{"fingerprint", e.fingerprint}, {"hopf_alpha_deg", num(e.hopf_deg)}, {"hopf_sigma_deg", num(e.sigma_deg)},
              {"nodes", nodes}, {"frequencies_Hz", e.frequencies_Hz}, {"model", e.model.string()}};
}

Evaluation from_json(const json& j) {
  Evaluation e;
  e.fingerprint = j.at("fingerprint").get<std::string>();
  e.hopf_deg = j.at("hopf_alpha_deg").is_number() ? j["hopf_alpha_deg"].get<double>() : kNaN;
  e.sigma_deg = j.at("hopf_sigma_deg").is_number() ? j["hopf_sigma_deg"].get<double>() : kNaN;
  for (const json& n : j.at("nodes"))
    e.nodes.push_back(Node{n.at("alpha_deg").get<double>(), n.at("share_of_sigma2").get<double>(),
                           n.at("frequency_variance").get<std::vector<double>>()});
  e.frequencies_Hz = j.at("frequencies_Hz").get<std::vector<double>>();
  e.model = j.at("model").get<std::string>();
  return e;
}

// Prediction variance of the small-amplitude response H(f) of group `group` (rule (b)).
std::vector<double> frequency_variance(const FitCovariance& cov, int group, const std::vector<double>& frequencies,
                                       double span, double speed) {
  int i_tau1 = -1, i_tau2 = -1, i_clp = -1, i_lo = -1, i_hi = -1;
  double phi_lo = -std::numeric_limits<double>::infinity(), phi_hi = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < cov.parameters.size(); ++i) {
    const FitParameter& p = cov.parameters[i];
    if (p.group != group) continue;
    const int k = static_cast<int>(i);
    if (p.name == "tau1_s") i_tau1 = k;
    else if (p.name == "tau2_s") i_tau2 = k;
    else if (p.name == "Clp") i_clp = k;
    else if (p.name.rfind("cl_st[", 0) == 0) {
      const double phi = std::stod(p.name.substr(6));
      if (phi < 0.0 && phi > phi_lo) { phi_lo = phi; i_lo = k; }
      if (phi > 0.0 && phi < phi_hi) { phi_hi = phi; i_hi = k; }
    }
  }
  std::vector<double> out(frequencies.size(), 0.0);
  const std::vector<int> index = {i_tau1, i_tau2, i_clp, i_lo, i_hi};
  if (std::count(index.begin(), index.end(), -1) > 0) return out;  // nothing to rank by
  Eigen::VectorXd q(5);
  for (int k = 0; k < 5; ++k) q[k] = cov.parameters[static_cast<std::size_t>(index[static_cast<std::size_t>(k)])].value;
  Eigen::MatrixXd s(5, 5);
  for (int a = 0; a < 5; ++a)
    for (int b = 0; b < 5; ++b) s(a, b) = cov.sigma(index[static_cast<std::size_t>(a)], index[static_cast<std::size_t>(b)]);
  const double dphi = (phi_hi - phi_lo) * kRadPerDeg;
  auto response = [&](const Eigen::VectorXd& v, double f) {
    const double w = 2.0 * 3.14159265358979323846 * f;
    const std::complex<double> i(0.0, 1.0);
    const double slope = (v[4] - v[3]) / dphi;
    return slope * (1.0 - i * w * v[1]) / (1.0 + i * w * v[0]) + i * w * v[2] * span / (2.0 * speed);
  };
  for (std::size_t m = 0; m < frequencies.size(); ++m) {
    Eigen::MatrixXd jac(2, 5);
    for (int k = 0; k < 5; ++k) {
      const double h = 1e-6 * (1.0 + std::abs(q[k]));
      Eigen::VectorXd up = q, down = q;
      up[k] += h;
      down[k] -= h;
      const std::complex<double> d = (response(up, frequencies[m]) - response(down, frequencies[m])) / (2.0 * h);
      jac(0, k) = d.real();
      jac(1, k) = d.imag();
    }
    out[m] = (jac * s * jac.transpose()).trace();
  }
  return out;
}

std::string plan_fingerprint(const CampaignPlan& plan, const AdaptiveOptions& a) {
  std::string s = std::string("adaptive-eval ") + WINGROCK_VERSION + " " + exact(a.from_deg) + " " + exact(a.to_deg) + " " +
                  exact(a.fd_relative_step);
  for (double f : a.frequencies_Hz) s += " " + exact(f);
  for (const CampaignCase& c : plan.cases) s += "\n" + c.name + "\n" + c.case_toml;
  return fnv_hex(s);
}

Evaluation evaluate(const CampaignPlan& plan, const fs::path& dir, int round, const AdaptiveOptions& a,
                    const std::vector<double>& frequencies, const CommandContext& ctx) {
  const fs::path eval_dir = dir / "adaptive" / ("eval-" + std::to_string(round));
  const fs::path cached = eval_dir / "evaluation.json";
  const std::string fp = plan_fingerprint(plan, a);
  if (fs::exists(cached)) {
    const json j = json::parse(read_text(cached), nullptr, false);
    if (j.is_object() && j.value("fingerprint", std::string()) == fp) return from_json(j);
  }
  fs::remove_all(eval_dir);
  fs::create_directories(eval_dir);
  std::ostringstream sink;
  const CommandContext quiet{sink, ctx.err, true, ctx.command_line};
  IdentifySettings s;
  s.campaign = (dir / "campaign.h5").string();
  s.model = "lag";
  s.out = (eval_dir / "model.toml").string();
  s.json = (eval_dir / "identify.json").string();
  if (const int rc = run_identify(s, quiet); rc != 0)
    throw std::runtime_error("adaptive round " + std::to_string(round) + ": wingrock identify failed (exit " +
                             std::to_string(rc) + ") on " + s.campaign);
  const std::string model_text = read_text(s.out);
  UncertaintyOptions u;
  u.from_deg = a.from_deg;
  u.to_deg = a.to_deg;
  u.amplitude_alpha_deg = kNaN;
  u.fd_relative_step = a.fd_relative_step;
  const UncertaintyResult r = propagate_uncertainty(model_text, s.out, u);
  const FitCovariance cov = read_fit_covariance(model_text, s.out);
  const rom::ModelDefinition model = rom::parse_model(model_text, s.out);

  Evaluation e;
  e.fingerprint = fp;
  e.hopf_deg = r.hopf_deg;
  e.sigma_deg = r.hopf_sigma_deg;
  e.frequencies_Hz = frequencies;
  e.model = s.out;
  const Eigen::Map<const Eigen::VectorXd> g(r.hopf_gradient.data(), static_cast<Eigen::Index>(r.hopf_gradient.size()));
  const double total = std::isfinite(e.sigma_deg) && e.sigma_deg > 0 ? e.sigma_deg * e.sigma_deg : 0.0;
  int groups = 0;
  for (const FitParameter& p : cov.parameters) groups = std::max(groups, p.group + 1);
  for (int k = 0; k < groups; ++k) {
    Node n;
    Eigen::VectorXd gk = Eigen::VectorXd::Zero(g.size());
    for (std::size_t i = 0; i < cov.parameters.size(); ++i)
      if (cov.parameters[i].group == k) {
        n.alpha_deg = cov.parameters[i].alpha_deg;
        gk[static_cast<Eigen::Index>(i)] = g[static_cast<Eigen::Index>(i)];
      }
    n.share = total > 0 && std::isfinite(gk.dot(cov.sigma * gk)) ? gk.dot(cov.sigma * gk) / total : 0.0;
    n.frequency_variance = frequency_variance(cov, k, frequencies, model.rig.span, model.rig.speed);
    e.nodes.push_back(n);
  }
  std::sort(e.nodes.begin(), e.nodes.end(), [](const Node& x, const Node& y) { return x.alpha_deg < y.alpha_deg; });
  write_text_atomically(cached, dump_json(to_json(e)));
  return e;
}

// Rules (a) and (b) of adaptive_campaign.hpp: the sets of round `round` from the evaluation of round - 1.
std::vector<AdaptiveChosenSet> decide(const Evaluation& e, int round, const AdaptiveOptions& a, const Templates& t,
                                      const std::vector<std::pair<double, double>>& run_before) {
  std::vector<AdaptiveChosenSet> sets;
  const std::string r = "r" + std::to_string(round) + "_";
  const double h = e.hopf_deg, sg = e.sigma_deg;
  const int forced_per_set = static_cast<int>(t.phi0_deg.size() * t.amplitude_deg.size());
  // (a) new nodes where the table is sparse around alpha_H
  for (int side : {-1, +1}) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Node& n : e.nodes)
      if ((n.alpha_deg - h) * side >= 0.0) nearest = std::min(nearest, std::abs(n.alpha_deg - h));
    const double gap = std::max(2.0 * a.k_sigma * sg, a.min_node_spacing_deg);
    if (nearest <= gap) continue;
    // a multiple of the resolution, written as its shortest decimal (26, not 26.000000000000004)
    // At least min_node_spacing_deg from alpha_H: nodes much closer together than sigma make the slope of
    // the growth rate between them (hence alpha_H) too noisy for the linearised sigma to hold.
    const double offset = std::max(a.k_sigma * sg, a.min_node_spacing_deg);
    const double alpha =
        std::stod(short_text(std::round((h + side * offset) / a.alpha_resolution_deg) * a.alpha_resolution_deg));
    bool exists = false;
    // no node within half the spacing floor of another (it would add cases, not information)
    const double too_close = std::max(1e-6, 0.5 * a.min_node_spacing_deg);
    for (const Node& n : e.nodes) exists = exists || std::abs(n.alpha_deg - alpha) < too_close;
    for (const AdaptiveChosenSet& c : sets) exists = exists || std::abs(c.theta_deg - alpha) < too_close;
    if (exists) continue;
    char why[512];
    std::snprintf(why, sizeof why,
                  "rule (a): the nearest alpha node %s alpha_H = %.4f deg is %s deg away (> max(2 k sigma, %.3g) = %.4f "
                  "deg, sigma = %.4f deg): a new node at alpha_H %s max(%.3g sigma, %.3g deg) = %s deg",
                  side < 0 ? "below" : "above", h, std::isfinite(nearest) ? short_text(nearest).c_str() : "infinitely",
                  a.min_node_spacing_deg, gap, sg, side < 0 ? "-" : "+", a.k_sigma, a.min_node_spacing_deg,
                  short_text(alpha).c_str());
    AdaptiveChosenSet s{r + "static_a" + name_tag(alpha), "static", alpha, t.phi_deg, static_cast<int>(t.phi_deg.size()),
                        std::string(why) + "; its static sweep (the first static set's roll angles)"};
    sets.push_back(s);
    AdaptiveChosenSet f{r + "forced_a" + name_tag(alpha), "forced", alpha, t.frequency_Hz,
                        forced_per_set * static_cast<int>(t.frequency_Hz.size()),
                        std::string(why) + "; its forced oscillations (the first forced set's amplitudes x frequencies)"};
    sets.push_back(f);
  }
  // (b) the nodes carrying most of sigma^2, at their least certain frequencies not yet run there (a
  // deterministic CFD case run twice adds no information, so no condition is repeated)
  std::vector<const Node*> ranked;
  for (const Node& n : e.nodes) ranked.push_back(&n);
  std::stable_sort(ranked.begin(), ranked.end(), [](const Node* x, const Node* y) { return x->share > y->share; });
  for (int k = 0; k < a.nodes_per_round && k < static_cast<int>(ranked.size()); ++k) {
    const Node& n = *ranked[static_cast<std::size_t>(k)];
    if (n.share < 0.01 || e.frequencies_Hz.empty()) break;
    std::vector<std::size_t> order(e.frequencies_Hz.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return n.frequency_variance[x] > n.frequency_variance[y]; });
    std::vector<double> chosen;
    std::string variances;
    for (std::size_t m : order) {
      if (static_cast<int>(chosen.size()) >= a.frequencies_per_node) break;
      const double f = e.frequencies_Hz[m];
      bool done = false;
      for (const auto& [alpha, freq] : run_before)
        done = done || (std::abs(alpha - n.alpha_deg) < 1e-6 && std::abs(freq - f) <= 1e-9 * f);
      if (done || !(n.frequency_variance[m] > 0.0)) continue;
      chosen.push_back(f);
      char v[96];
      std::snprintf(v, sizeof v, "%s%s Hz (%.3g)", variances.empty() ? "" : ", ", short_text(f).c_str(), n.frequency_variance[m]);
      variances += v;
    }
    if (chosen.empty()) continue;  // every candidate already run at this node
    char why[768];
    std::snprintf(why, sizeof why,
                  "rule (b): the node at alpha %s deg carries %.1f %% of sigma^2; the lag model's small-amplitude "
                  "response there is least certain, among the candidates not yet run at this node, at %s "
                  "(prediction variance of H(f), per rad^2)",
                  short_text(n.alpha_deg).c_str(), 100.0 * n.share, variances.c_str());
    sets.push_back(AdaptiveChosenSet{r + "refine_a" + name_tag(n.alpha_deg), "forced", n.alpha_deg, chosen,
                                     forced_per_set * static_cast<int>(chosen.size()), why});
  }
  return sets;
}

std::string round_toml(const std::vector<AdaptiveChosenSet>& sets, int round, const Evaluation& e, const Templates& t) {
  std::ostringstream o;
  o << "# wingrock adaptive campaign: round " << round << ", decided from the store after round " << round - 1
    << " (Hopf alpha " << short_text(e.hopf_deg) << " +- " << short_text(e.sigma_deg) << " deg).\n"
    << "# Generated: do not edit (the loop reads it back as the record of this round's decision).\n";
  for (const AdaptiveChosenSet& s : sets) {
    o << "\n# " << s.reason << "\n[set." << s.set << "]\nkind = " << quoted(s.kind) << "\n";
    o << "theta_deg = " << toml_list({s.theta_deg}) << "\n";
    if (s.kind == "static") {
      o << "base_case = " << quoted(t.static_base) << "\nphi_deg = " << toml_list(s.values) << "\n";
    } else {
      o << "base_case = " << quoted(t.forced_base) << "\nnode = " << quoted(t.node)
        << "\nphi0_deg = " << toml_list(t.phi0_deg) << "\namplitude_deg = " << toml_list(t.amplitude_deg)
        << "\nfrequency_Hz = " << toml_list(s.values) << "\ncycles = " << exact(t.cycles)
        << "\nsteps_per_cycle = " << t.steps_per_cycle << "\n";
    }
  }
  return o.str();
}

json sets_json(const std::vector<AdaptiveChosenSet>& sets) {
  json a = json::array();
  for (const auto& s : sets)
    a.push_back({{"set", s.set}, {"kind", s.kind}, {"theta_deg", s.theta_deg},
                 {s.kind == "static" ? "phi_deg" : "frequency_Hz", s.values}, {"cases", s.cases}, {"reason", s.reason}});
  return a;
}

std::vector<AdaptiveChosenSet> sets_from_json(const json& a) {
  std::vector<AdaptiveChosenSet> v;
  for (const json& s : a) {
    AdaptiveChosenSet c;
    c.set = s.at("set").get<std::string>();
    c.kind = s.at("kind").get<std::string>();
    c.theta_deg = s.at("theta_deg").get<double>();
    c.values = s.at(c.kind == "static" ? "phi_deg" : "frequency_Hz").get<std::vector<double>>();
    c.cases = s.at("cases").get<int>();
    c.reason = s.at("reason").get<std::string>();
    v.push_back(c);
  }
  return v;
}

fs::path round_file(const fs::path& dir, int n, const char* ext) {
  return dir / "adaptive" / ("round-" + std::to_string(n) + ext);
}

json round_json(const AdaptiveRound& r) {
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json nodes = json::array();
  for (std::size_t i = 0; i < r.node_alpha_deg.size(); ++i)
    nodes.push_back({{"alpha_deg", r.node_alpha_deg[i]}, {"share_of_sigma2", r.node_share[i]}});
  return json{{"round", r.round}, {"cases", r.cases}, {"hopf_alpha_deg", num(r.hopf_deg)}, {"hopf_sigma_deg", num(r.sigma_deg)},
              {"nodes", nodes}, {"decision", r.decision}, {"next_round_sets", sets_json(r.next)},
              {"next_round_read_from_file", r.decided_before}};
}

}  // namespace

void declare_adaptive_options(OptionTable& t) {
  using T = OptionType;
  t.declare(optional_option_spec("adaptive.target_sigma_deg", T::number, "deg",
                                 "adaptive mode (on when given): stop when sigma of the Hopf alpha is at most this",
                                 greater_than(0.0)));
  t.declare(option_spec("adaptive.max_rounds", T::integer, std::int64_t{6}, "", "generated rounds at most", in_range(0, 1000)));
  t.declare(option_spec("adaptive.max_cases", T::integer, std::int64_t{400}, "",
                        "case budget of the whole campaign (its own sets + generated rounds)", at_least(1)));
  t.declare(option_spec("adaptive.from_deg", T::number, 15.0, "deg", "Hopf search range: start", in_range(-90, 90)));
  t.declare(option_spec("adaptive.to_deg", T::number, 35.0, "deg", "Hopf search range: end (> from_deg)", in_range(-90, 90)));
  t.declare(option_spec("adaptive.k_sigma", T::number, 1.0, "", "rule (a): new alpha nodes at alpha_H +- k_sigma sigma",
                        greater_than(0.0)));
  t.declare(option_spec("adaptive.alpha_resolution_deg", T::number, 0.05, "deg", "new node angles are multiples of this",
                        greater_than(0.0)));
  t.declare(option_spec("adaptive.min_node_spacing_deg", T::number, 0.25, "deg",
                        "rule (a): no new node while one lies this close to alpha_H on that side", at_least(0.0)));
  t.declare(option_spec("adaptive.nodes_per_round", T::integer, std::int64_t{2}, "",
                        "rule (b): alpha nodes with the largest share of sigma^2 that get forced cases each round",
                        in_range(0, 100)));
  t.declare(optional_option_spec("adaptive.frequencies_Hz", T::number_array, "Hz",
                                 "rule (b): candidate frequencies (default: 8 log-spaced over the first forced set's range)",
                                 greater_than(0.0)));
  t.declare(option_spec("adaptive.frequencies_per_node", T::integer, std::int64_t{2}, "",
                        "rule (b): new frequencies per refined node and round", in_range(1, 100)));
  t.declare(option_spec("adaptive.fd_relative_step", T::number, 1e-3, "",
                        "sensitivity step of the Hopf alpha, x each parameter's standard error", in_range(1e-8, 1.0)));
  t.declare(option_spec("adaptive.executor", T::choice, std::string("cfd"), "",
                        "what runs the cases: cfd (wingrock solve) or model (adaptive.model evaluated along the "
                        "case's motion: planning studies, never CFD)",
                        {}, {"cfd", "model"}));
  t.declare(optional_option_spec("adaptive.model", T::string, "",
                                 "executor = model: the model file (relative to the campaign file)"));
  t.declare(option_spec("adaptive.model_noise_cl", T::number, 0.0, "", "executor = model: noise standard deviation added to Cl",
                        at_least(0.0)));
  t.declare(option_spec("adaptive.model_seed", T::integer, std::int64_t{1}, "", "executor = model: noise seed",
                        in_range(0, 4294967295.0)));
}

void check_adaptive_keys(ResolvedOptions& o) {
  if (o.given("adaptive.target_sigma_deg")) return;
  std::vector<std::string> keys;
  for (const auto& [key, entry] : o.entries())
    if (key.rfind("adaptive.", 0) == 0) {
      if (o.given(key))
        throw UsageError(o.where(key) + ": key '" + key + "': the adaptive mode is on only with adaptive.target_sigma_deg");
      keys.push_back(key);
    }
  for (const std::string& key : keys) o.erase(key);
}

std::string AdaptiveOptions::validate() const {
  if (!(target_sigma_deg > 0.0)) return "adaptive.target_sigma_deg: expected > 0";
  if (!(to_deg > from_deg)) return "adaptive.to_deg: expected > adaptive.from_deg";
  if (!(k_sigma > 0.0)) return "adaptive.k_sigma: expected > 0";
  if (!(alpha_resolution_deg > 0.0)) return "adaptive.alpha_resolution_deg: expected > 0";
  if (max_rounds < 0) return "adaptive.max_rounds: expected >= 0";
  if (max_cases < 1) return "adaptive.max_cases: expected >= 1";
  if (nodes_per_round < 0) return "adaptive.nodes_per_round: expected >= 0";
  for (double f : frequencies_Hz)
    if (!(f > 0.0)) return "adaptive.frequencies_Hz: expected values > 0";
  if (executor != "cfd" && executor != "model") return "adaptive.executor: expected cfd or model";
  if (executor == "model" && model.empty()) return "adaptive.model: executor = \"model\" needs a model file";
  if (executor == "cfd" && !model.empty()) return "adaptive.model: only used with executor = \"model\"";
  return {};
}

bool adaptive_requested(const fs::path& campaign_file) {
  try {
    return campaign_options().load_file(campaign_file).given("adaptive.target_sigma_deg");
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
}

AdaptiveOptions read_adaptive_options(const fs::path& file) {
  ResolvedOptions o;
  try {
    o = campaign_options().load_file(file);
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
  if (!o.given("adaptive.target_sigma_deg"))
    throw UsageError(file.string() + ": key 'adaptive.target_sigma_deg': the adaptive mode needs it (the requested sigma)");
  AdaptiveOptions a;
  a.target_sigma_deg = o.number("adaptive.target_sigma_deg");
  a.max_rounds = static_cast<int>(o.integer("adaptive.max_rounds"));
  a.max_cases = static_cast<int>(o.integer("adaptive.max_cases"));
  a.from_deg = o.number("adaptive.from_deg");
  a.to_deg = o.number("adaptive.to_deg");
  a.k_sigma = o.number("adaptive.k_sigma");
  a.alpha_resolution_deg = o.number("adaptive.alpha_resolution_deg");
  a.min_node_spacing_deg = o.number("adaptive.min_node_spacing_deg");
  a.nodes_per_round = static_cast<int>(o.integer("adaptive.nodes_per_round"));
  if (o.has("adaptive.frequencies_Hz")) a.frequencies_Hz = o.numbers("adaptive.frequencies_Hz");
  a.frequencies_per_node = static_cast<int>(o.integer("adaptive.frequencies_per_node"));
  a.fd_relative_step = o.number("adaptive.fd_relative_step");
  a.executor = o.string("adaptive.executor");
  if (o.has("adaptive.model")) {
    const fs::path m = o.string("adaptive.model");
    a.model = m.is_absolute() ? m : (file.parent_path() / m).lexically_normal();
  }
  a.model_noise_cl = o.number("adaptive.model_noise_cl");
  a.model_seed = static_cast<std::uint64_t>(o.integer("adaptive.model_seed"));
  if (const std::string problem = a.validate(); !problem.empty()) {
    const std::string key = problem.substr(0, problem.find(':'));
    throw UsageError(o.where(o.has(key) ? key : "adaptive.target_sigma_deg") + ": key '" + key + "'" +
                     problem.substr(problem.find(':')));
  }
  return a;
}

int run_adaptive_campaign_command(const std::string& campaign_file, const std::string& out, const std::string& json_file,
                                  const CommandContext& ctx) {
  const CampaignPlan plan = load_campaign(campaign_file);
  const fs::path dir = out.empty() ? plan.directory : fs::path(out);
  check_output_folder(dir, out.empty() ? "campaign.directory" : "--out");
  if (!json_file.empty()) check_output_file(json_file, "--json");
  AdaptiveSummary s;
  try {
    s = run_adaptive_campaign(campaign_file, dir, ctx);
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& e) {
    ctx.err << "wingrock: error: adaptive campaign stopped: " << e.what() << "\n";
    return 1;
  }
  ctx.out << "campaign (adaptive): " << s.rounds.size() << " round(s), " << s.cases << " cases; Hopf alpha "
          << short_text(s.hopf_deg) << " +- " << short_text(s.sigma_deg) << " deg; stopped: " << s.stop_reason << "\n";
  for (const AdaptiveRound& r : s.rounds)
    ctx.out << "  round " << r.round << ": " << r.cases << " cases, Hopf alpha " << short_text(r.hopf_deg) << " +- "
            << short_text(r.sigma_deg) << " deg -> " << r.decision << "\n";
  ctx.out << "  store " << s.store.string() << ", log " << s.log.string() << "\n";
  if (!json_file.empty()) {
    json j = json::parse(read_text(s.log));
    j["store"] = s.store.string();
    j["hopf_alpha_deg"] = s.hopf_deg;
    j["hopf_sigma_deg"] = s.sigma_deg;
    j["cases"] = s.cases;
    write_text_atomically(json_file, dump_json(j));
  }
  return 0;
}

AdaptiveSummary run_adaptive_campaign(const fs::path& campaign_file, const fs::path& dir, const CommandContext& ctx) {
  if (launched_by_mpi())
    throw UsageError(campaign_file.string() + ": key 'adaptive.target_sigma_deg': the adaptive mode runs serially in this "
                     "version (start it without mpirun/srun; the cases of a plain campaign can use ranks)");
  const AdaptiveOptions a = read_adaptive_options(campaign_file);
  ResolvedOptions o;
  try {
    o = campaign_options().load_file(campaign_file);
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
  const Templates templates = read_templates(o, campaign_file);
  // Default candidates: 8 log-spaced from the forced set's lowest to its highest frequency (rounded to
  // 3 significant digits), so rule (b) has conditions the campaign has not run yet.
  std::vector<double> frequencies = a.frequencies_Hz;
  if (frequencies.empty()) {
    const auto [lo, hi] = std::minmax_element(templates.frequency_Hz.begin(), templates.frequency_Hz.end());
    const int count = *hi > *lo ? 8 : 1;
    for (int i = 0; i < count; ++i) {
      char b[32];
      std::snprintf(b, sizeof b, "%.3g", *lo * std::pow(*hi / *lo, count > 1 ? i / double(count - 1) : 0.0));
      frequencies.push_back(std::stod(b));
    }
  }

  CaseRunner runner;
  std::string source = "fullorder", description_note;
  if (a.executor == "model") {
    ModelExecutorOptions m;
    m.model_file = a.model;
    m.noise_cl = a.model_noise_cl;
    m.seed = a.model_seed;
    runner = model_case_runner(m);
    source = "model";
    description_note = " [model executor: every record evaluated from " + a.model.string() + ", not CFD]";
  } else {
    runner = solve_case_runner(ctx);
  }

  fs::create_directories(dir / "adaptive");
  AdaptiveSummary summary;
  summary.store = dir / "campaign.h5";
  summary.log = dir / "adaptive" / "log.json";
  std::string extra;  // the sets of the rounds decided so far
  json log_rounds = json::array();
  auto write_log = [&](const std::string& stop) {
    json j{{"command", "campaign"}, {"mode", "adaptive"}, {"campaign_file", campaign_file.string()},
           {"executor", a.executor}, {"target_sigma_deg", a.target_sigma_deg}, {"max_rounds", a.max_rounds},
           {"max_cases", a.max_cases}, {"rounds", log_rounds}, {"stop_reason", stop},
           {"wingrock_version", WINGROCK_VERSION}, {"command_line", ctx.command_line}};
    if (a.executor == "model") j["model"] = a.model.string();
    write_text_atomically(summary.log, dump_json(j));
  };
  for (int n = 0;; ++n) {
    CampaignPlan plan = load_campaign(campaign_file, extra);
    plan.source = source;
    plan.description += description_note;
    MpiSession serial;  // a fresh counter per round (serial: never MPI here)
    if (!ctx.quiet) ctx.err << "campaign: adaptive round " << n << ": " << plan.cases.size() << " cases\n";
    const CampaignRunSummary run = run_campaign(plan, dir, runner, serial, ctx);
    if (run.failed > 0) {
      std::string why;
      for (const auto& f : run.failures) why += "; " + f;
      throw std::runtime_error("adaptive round " + std::to_string(n) + ": " + std::to_string(run.failed) +
                               " case(s) failed" + why);
    }
    const Evaluation e = evaluate(plan, dir, n, a, frequencies, ctx);
    AdaptiveRound round;
    round.round = n;
    round.cases = static_cast<int>(plan.cases.size());
    round.hopf_deg = e.hopf_deg;
    round.sigma_deg = e.sigma_deg;
    for (const Node& node : e.nodes) {
      round.node_alpha_deg.push_back(node.alpha_deg);
      round.node_share.push_back(node.share);
    }
    std::string stop;
    if (!std::isfinite(e.hopf_deg) || !std::isfinite(e.sigma_deg)) stop = "no_hopf";
    else if (e.sigma_deg <= a.target_sigma_deg) stop = "target_reached";
    else if (n >= a.max_rounds) stop = "round_limit";
    const fs::path next_toml = round_file(dir, n + 1, ".toml"), next_json = round_file(dir, n + 1, ".json");
    if (stop.empty()) {
      if (fs::exists(next_toml)) {
        round.decided_before = true;
        const json j = json::parse(read_text(next_json), nullptr, false);
        if (j.is_object() && j.contains("sets")) round.next = sets_from_json(j["sets"]);
      } else {
        // (alpha deg, frequency Hz) of the forced cases planned so far, from their names (..._f<Hz>)
        std::vector<std::pair<double, double>> run_before;
        for (const CampaignCase& c : plan.cases)
          if (c.kind == "forced" && c.name.rfind("_f") != std::string::npos)
            run_before.emplace_back(c.theta * kDegPerRad, std::stod(c.name.substr(c.name.rfind("_f") + 2)));
        round.next = decide(e, n + 1, a, templates, run_before);
        int added = 0;
        for (const auto& s : round.next) added += s.cases;
        if (round.next.empty()) stop = "nothing_to_add";
        else if (round.cases + added > a.max_cases) stop = "case_budget";
        else {
          json j{{"round", n + 1}, {"decided_from_round", n}, {"hopf_alpha_deg", e.hopf_deg}, {"hopf_sigma_deg", e.sigma_deg},
                 {"sets", sets_json(round.next)}};
          write_text_atomically(next_json, dump_json(j));
          write_text_atomically(next_toml, round_toml(round.next, n + 1, e, templates));
        }
      }
    }
    if (!stop.empty()) round.next.clear();
    round.decision = stop.empty() ? "continue" : stop;
    if (!ctx.quiet) {
      ctx.err << "campaign: adaptive round " << n << ": Hopf alpha " << short_text(e.hopf_deg) << " +- "
              << short_text(e.sigma_deg) << " deg (target " << short_text(a.target_sigma_deg) << ") -> " << round.decision;
      if (stop.empty()) {
        int added = 0;
        for (const auto& s : round.next) added += s.cases;
        ctx.err << ": round " << n + 1 << " adds " << added << " cases" << (round.decided_before ? " (decided before)" : "");
      }
      ctx.err << "\n";
    }
    log_rounds.push_back(round_json(round));
    summary.rounds.push_back(round);
    write_log(stop);
    if (!stop.empty()) {
      summary.stop_reason = stop;
      summary.hopf_deg = e.hopf_deg;
      summary.sigma_deg = e.sigma_deg;
      summary.cases = round.cases;
      return summary;
    }
    extra += "\n" + read_text(next_toml);
  }
}

}  // namespace wingrock::cli
