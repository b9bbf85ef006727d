#include "wingrock/campaign_plan.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "wingrock/adaptive_campaign.hpp"
#include "wingrock/command_context.hpp"
#include "wingrock/solve_case.hpp"

namespace wingrock::cli {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

OptionTable make_table() {
  using T = OptionType;
  OptionTable t;
  t.declare(option_spec("campaign.description", T::string, std::string(), "", "what the campaign is for (stored in the campaign store)"));
  t.declare(option_spec("campaign.base_case", T::string, {}, "",
                 "the `wingrock solve` case file every case starts from (mesh, flow, numerics), relative to this file"));
  t.declare(option_spec("campaign.directory", T::string, std::string("campaign"), "",
                 "output folder (cases/, campaign.h5), relative to this file; `--out` overrides it"));
  t.declare(option_spec("set.*.kind", T::choice, {}, "", "what each case of the set runs", {}, {"static", "forced", "free", "rotary"}));
  t.declare(optional_option_spec("set.*.base_case", T::string, "",
                          "this set's base case instead of campaign.base_case (static sets need a steady one, the others an unsteady one)"));
  t.declare(optional_option_spec("set.*.theta_deg", T::number_array, "deg",
                          "sting pitch angles theta (the angle of attack at phi = 0)", in_range(-90.0, 90.0)));
  t.declare(optional_option_spec("set.*.phi_deg", T::number_array, "deg", "static: roll angles phi", in_range(-180.0, 180.0)));
  t.declare(option_spec("set.*.priority", T::integer, std::int64_t{0}, "",
                 "cases of sets with a higher priority start first (within one priority: the costliest first, "
                 "which keeps MPI ranks busy to the end); e.g. the data a model is fitted to before the runs it is "
                 "checked against"));
  t.declare(option_spec("set.*.node", T::string, std::string("wing"), "",
                 "forced, free, rotary: the motion node of the base case that moves (its [motion.<node>] law is replaced)"));
  t.declare(optional_option_spec("set.*.phi0_deg", T::number_array, "deg", "forced: mean roll angles; free: release angles",
                          in_range(-180.0, 180.0)));
  t.declare(optional_option_spec("set.*.amplitude_deg", T::number_array, "deg", "forced: roll amplitudes", greater_than(0.0)));
  t.declare(optional_option_spec("set.*.frequency_Hz", T::number_array, "Hz", "forced: oscillation frequencies", greater_than(0.0)));
  t.declare(option_spec("set.*.cycles", T::number, 2.0, "", "forced: oscillation cycles per case", greater_than(0.0)));
  t.declare(option_spec("set.*.steps_per_cycle", T::integer, std::int64_t{100}, "", "forced: time steps per cycle", at_least(4)));
  t.declare(option_spec("set.*.settle_steps", T::integer, std::int64_t{0}, "",
                 "forced, free: > 0 starts each case from a developed flow instead of an impulsive start: a "
                 "precursor run with the wing held at the start angle (settle_steps steps of 1000 x the case's "
                 "time step, each to settle_drop_orders or settle_inner_iterations; cases/<name>/settle/) whose "
                 "checkpoint the case starts from (time.initial_state)",
                 at_least(0)));
  t.declare(option_spec("set.*.settle_inner_iterations", T::integer, std::int64_t{100}, "",
                 "forced, free: inner iterations per precursor step (settle_steps), at most", at_least(1)));
  t.declare(option_spec("set.*.settle_drop_orders", T::number, 5.0, "",
                 "forced, free: orders of inner residual drop that end a precursor step", greater_than(0.0)));
  t.declare(optional_option_spec("set.*.omega_hat", T::number_array, "",
                          "rotary: conical rotation rates Omega b / (2 V) about the free-stream direction"));
  t.declare(optional_option_spec("set.*.inertia_kg_m2", T::number, "kg m^2", "free: roll inertia of the rig", greater_than(0.0)));
  t.declare(option_spec("set.*.coulomb_friction_N_m", T::number, 0.0, "N m", "free: bearing Coulomb friction", at_least(0.0)));
  t.declare(option_spec("set.*.viscous_friction_N_m_s", T::number, 0.0, "N m s", "free: bearing viscous friction", at_least(0.0)));
  t.declare(option_spec("set.*.coupling", T::choice, std::string("strong"), "", "free: fluid-body coupling", {}, {"strong", "loose"}));
  t.declare(optional_option_spec("set.*.time_step_s", T::number, "s", "free, rotary: physical time step (default: the base case's)",
                          greater_than(0.0)));
  t.declare(optional_option_spec("set.*.duration_s", T::number, "s", "free, rotary: simulated time (default: the base case's steps)",
                          greater_than(0.0)));
  declare_adaptive_options(t);  // [adaptive]: the adaptive mode (adaptive_campaign.hpp)
  return t;
}

[[noreturn]] void fail(const ResolvedOptions& o, const std::string& key, const std::string& message) {
  throw UsageError(o.where(key) + ": key '" + key + "': " + message);
}

// "20", "-5", "2.5" -> a name fragment (digits, '-', '.').
std::string value_text(double degrees) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", degrees);
  return buffer;
}

// Sets a dotted key in a TOML table, creating tables on the way.
template <class T>
void set_value(toml::table& root, const std::string& dotted, T value) {
  toml::table* t = &root;
  std::size_t start = 0;
  for (std::size_t dot = dotted.find('.'); dot != std::string::npos; dot = dotted.find('.', start)) {
    const std::string part = dotted.substr(start, dot - start);
    if (!t->contains(part)) t->insert(part, toml::table{});
    t = (*t)[part].as_table();
    if (!t) throw std::logic_error("campaign: '" + part + "' is not a table");
    start = dot + 1;
  }
  t->insert_or_assign(dotted.substr(start), std::move(value));
}


// Motion keys a set keeps from the base case's node (the axis and where it is); the law's keys go.
const std::set<std::string> kKeptMotionKeys = {"parent", "axis", "origin_m", "axis_along_free_stream"};

// The keys each set kind reads (one given for another kind is an error, not silently ignored).
const std::map<std::string, std::set<std::string>>& kind_keys() {
  static const std::map<std::string, std::set<std::string>> keys = {
      {"static", {"phi_deg"}},
      {"forced", {"node", "phi0_deg", "amplitude_deg", "frequency_Hz", "cycles", "steps_per_cycle", "settle_steps",
                  "settle_inner_iterations", "settle_drop_orders"}},
      {"free", {"node", "phi0_deg", "inertia_kg_m2", "coulomb_friction_N_m", "viscous_friction_N_m_s", "coupling",
                "time_step_s", "duration_s", "settle_steps", "settle_inner_iterations", "settle_drop_orders"}},
      {"rotary", {"node", "omega_hat", "time_step_s", "duration_s"}},
  };
  return keys;
}

void check_set_keys(const ResolvedOptions& o, const std::string& set, const std::string& kind) {
  const std::string prefix = "set." + set + ".";
  const std::set<std::string> common = {"kind", "base_case", "theta_deg", "priority"};
  for (const auto& [key, entry] : o.entries()) {
    if (key.rfind(prefix, 0) != 0 || !o.given(key)) continue;
    const std::string name = key.substr(prefix.size());
    if (!common.count(name) && !kind_keys().at(kind).count(name))
      throw UsageError(o.where(key) + ": key '" + key + "': not used by " + kind + " sets");
  }
}

// The base case: it must load as `wingrock solve` would load it; its text (not its resolved form) is what
// each case extends, so a case file reads like the base file with the set's values written in. Paths
// inside it are relative to it and the cases live elsewhere, so they are made absolute.
toml::table load_base(const ResolvedOptions& o, const std::string& key, const std::filesystem::path& path) {
  try {
    (void)load_solve_case(path);
  } catch (const UsageError& e) {
    fail(o, key, std::string("the base case does not load: ") + e.what());
  }
  toml::table t;
  try {
    t = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    fail(o, key, std::string("cannot parse the base case: ") + e.what());
  }
  auto absolute = [&](toml::table* table) {
    if (!table) return;
    if (auto file = (*table)["file"].value<std::string>()) {
      const std::filesystem::path p = *file;
      if (!p.is_absolute())
        table->insert_or_assign("file", std::filesystem::absolute(path.parent_path() / p).lexically_normal().string());
    }
  };
  absolute(t["mesh"].as_table());
  if (auto* components = t["component"].as_table())
    for (auto& [name, node] : *components) absolute(node.as_table());
  return t;
}

}  // namespace

const OptionTable& campaign_options() {
  static const OptionTable table = make_table();
  return table;
}

std::string campaign_file_reference() {
  return campaign_options().markdown(
      {{"campaign", "The campaign as a whole: the base case and where results go."},
       {"set", "One table per set of cases, `[set.<name>]`: a kind and value lists; the set expands into the "
               "product of its lists, one case per combination."}});
}

CampaignPlan load_campaign(const std::filesystem::path& file, const std::string& extra_sets) {
  ResolvedOptions o;
  try {
    if (extra_sets.empty()) {
      o = campaign_options().load_file(file);
    } else {
      (void)campaign_options().load_file(file);  // the file's own errors name the file's lines
      std::ifstream in(file, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf() << "\n" << extra_sets;
      o = campaign_options().load_string(text.str(), file.string());
    }
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
  check_adaptive_keys(o);
  CampaignPlan plan;
  plan.file = file;
  const std::filesystem::path here = file.parent_path();
  const std::filesystem::path dir = o.string("campaign.directory");
  if (dir.empty()) fail(o, "campaign.directory", "expected a folder name, got an empty string");
  plan.directory = (dir.is_absolute() ? dir : here / dir).lexically_normal();
  plan.description = o.string("campaign.description");
  const std::filesystem::path base = o.string("campaign.base_case");
  plan.base_case = base.is_absolute() ? base : here / base;

  const std::vector<std::string> sets = o.names_of("set.*.kind");
  if (sets.empty()) throw UsageError(file.string() + ": no [set.<name>] table with a kind: the campaign has no cases");
  std::set<std::string> names;
  for (const std::string& set : sets) {
    const std::string key = "set." + set;
    const std::string kind = o.string(key + ".kind");
    check_set_keys(o, set, kind);
    auto list = [&](const std::string& name) -> const std::vector<double>& {
      const std::string k = key + "." + name;
      if (!o.has(k)) throw UsageError(o.where(key + ".kind") + ": set '" + set + "' (kind " + kind + ") needs '" + k + "'");
      if (o.numbers(k).empty()) fail(o, k, "expected at least one value");
      return o.numbers(k);
    };
    // The base case of this set: parsed once, paths made absolute, its kind checked.
    std::filesystem::path base_path = plan.base_case;
    if (o.has(key + ".base_case")) {
      const std::filesystem::path b = o.string(key + ".base_case");
      base_path = b.is_absolute() ? b : here / b;
    }
    const std::string base_key = o.has(key + ".base_case") ? key + ".base_case" : "campaign.base_case";
    toml::table base = load_base(o, base_key, base_path);
    const bool unsteady_base = base.contains("time");
    // Pattern keys have no resolved default: read the declared one when the set does not give a value.
    auto declared = [&](const std::string& name) { return campaign_options().find(key + "." + name)->default_value; };
    auto text_of = [&](const std::string& name) {
      return o.has(key + "." + name) ? o.string(key + "." + name) : std::get<std::string>(declared(name));
    };
    auto number_of = [&](const std::string& name) {
      return o.has(key + "." + name) ? o.number(key + "." + name) : std::get<double>(declared(name));
    };
    auto integer_of = [&](const std::string& name) {
      return o.has(key + "." + name) ? o.integer(key + "." + name) : std::get<std::int64_t>(declared(name));
    };
    const std::string node = text_of("node");
    if (kind == "static" && unsteady_base)
      fail(o, base_key, "set '" + set + "' is static: it needs a steady base case (no [time] table); give set." + set + ".base_case");
    if (kind != "static") {
      if (!unsteady_base) fail(o, base_key, "set '" + set + "' (" + kind + ") needs an unsteady base case (a [time] table)");
      if (!base["motion"][node].as_table())
        fail(o, key + ".node", "the base case " + base_path.string() + " has no [motion." + node + "] table");
    }
    const std::int64_t settle_steps = kind == "forced" || kind == "free" ? integer_of("settle_steps") : 0;
    // The precursor of a case that starts at angle start_deg with time step dt: the wing held there
    // (law "fixed"), steps of 1000 dt (the physical-time term ~ 1e-3 of the pseudo-time one: a steady
    // solve), its checkpoint every step; the case starts from it.
    auto settle_case = [&](const toml::table& t, double start_deg, double dt) {
      toml::table s = t;
      toml::table& motion = *s["motion"][node].as_table();
      for (auto it = motion.begin(); it != motion.end();) {
        const std::string k(it->first.str());
        it = kKeptMotionKeys.count(k) ? std::next(it) : motion.erase(it);
      }
      motion.insert_or_assign("law", "fixed");
      motion.insert_or_assign("theta0_deg", start_deg);
      toml::table& time = *s["time"].as_table();
      time.erase("steps_per_period");
      time.erase("initial_state");
      time.insert_or_assign("time_step_s", 1000.0 * dt);
      time.insert_or_assign("steps", settle_steps);
      time.insert_or_assign("inner_iterations", integer_of("settle_inner_iterations"));
      time.insert_or_assign("inner_drop_orders", number_of("settle_drop_orders"));
      set_value(s, "output.checkpoint_interval", std::int64_t{1});
      // A held wing's record is static (a forced record needs the case's Fourier law, which the
      // precursor does not have).
      set_value(s, "output.record_kind", std::string("static"));
      return s;
    };
    auto add = [&](CampaignCase c, toml::table t, const std::string& description, const std::string& list_key,
                   double start_deg = 0.0, double dt = 0.0) {
      if (!names.insert(c.name).second) fail(o, list_key, "two cases named '" + c.name + "' (a value is listed twice)");
      const std::string head = "# case " + c.name + " of campaign " + file.filename().string() + " (set '" + set + "': " + description + ")\n";
      if (settle_steps > 0) {
        if (!(dt > 0.0)) fail(o, key + ".settle_steps", "needs the case's time step (give " + key + ".time_step_s)");
        toml::table s = settle_case(t, start_deg, dt);
        set_value(s, "output.record_name", c.name + "_settle");
        std::ostringstream settle;
        settle << "# precursor of " << c.name << ": the wing held at " << value_text(start_deg) << " deg (" << key
               << ".settle_steps)\n"
               << toml::toml_formatter(s) << "\n";
        c.settle_toml = settle.str();
        set_value(t, "time.initial_state", std::string("settle/checkpoint.h5"));
        c.cost += static_cast<double>(settle_steps * integer_of("settle_inner_iterations")) / 10.0;
      }
      std::ostringstream text;
      text << head << toml::toml_formatter(t) << "\n";
      c.case_toml = text.str();
      plan.cases.push_back(std::move(c));
    };
    auto unsteady_case = [&](const std::string& law) {
      toml::table t = base;
      set_value(t, "flow.beta_deg", 0.0);
      set_value(t, "output.record_kind", kind);
      toml::table& motion = *t["motion"][node].as_table();
      for (auto it = motion.begin(); it != motion.end();) {
        const std::string k(it->first.str());
        it = kKeptMotionKeys.count(k) ? std::next(it) : motion.erase(it);
      }
      motion.insert_or_assign("law", law);
      return t;
    };
    for (double theta_deg : list("theta_deg")) {
      CampaignCase proto;
      proto.set = set;
      proto.kind = kind;
      proto.theta = theta_deg * kDeg;
      proto.priority = integer_of("priority");
      const std::string prefix = kind + "_" + set + "_a" + value_text(theta_deg);
      if (kind == "static") {
        for (double phi_deg : list("phi_deg")) {
          CampaignCase c = proto;
          c.phi = phi_deg * kDeg;
          c.name = prefix + "_p" + value_text(phi_deg);
          c.cost = 50.0;
          // The rolled wing posed through the free stream (docs/conventions.md).
          toml::table t = base;
          set_value(t, "flow.alpha_deg", std::atan(std::tan(c.theta) * std::cos(c.phi)) / kDeg);
          set_value(t, "flow.beta_deg", std::asin(std::sin(c.theta) * std::sin(c.phi)) / kDeg);
          add(c, t, "theta " + value_text(theta_deg) + " deg, phi " + value_text(phi_deg) + " deg", key + ".phi_deg");
        }
      } else if (kind == "forced") {
        const double cycles = number_of("cycles");
        const auto per_cycle = integer_of("steps_per_cycle");
        for (double phi0 : list("phi0_deg"))
          for (double amplitude : list("amplitude_deg"))
            for (double frequency : list("frequency_Hz")) {
              CampaignCase c = proto;
              c.phi = phi0 * kDeg;
              c.name = prefix + "_p" + value_text(phi0) + "_d" + value_text(amplitude) + "_f" + value_text(frequency);
              toml::table t = unsteady_case("fourier");
              set_value(t, "flow.alpha_deg", theta_deg);
              toml::table& motion = *t["motion"][node].as_table();
              motion.insert_or_assign("mean_deg", phi0);
              motion.insert_or_assign("amplitude_deg", amplitude);
              motion.insert_or_assign("frequency_Hz", frequency);
              toml::table& time = *t["time"].as_table();
              time.erase("time_step_s");
              const auto steps = static_cast<std::int64_t>(std::llround(cycles * static_cast<double>(per_cycle)));
              time.insert_or_assign("steps", steps);
              time.insert_or_assign("steps_per_period", per_cycle);
              set_value(t, "output.record_name", c.name);
              c.cost = static_cast<double>(steps);
              add(c, t, "theta " + value_text(theta_deg) + " deg, phi0 " + value_text(phi0) + " deg, amplitude " +
                            value_text(amplitude) + " deg, " + value_text(frequency) + " Hz",
                  key + ".frequency_Hz", phi0, 1.0 / (frequency * static_cast<double>(per_cycle)));
            }
      } else {
        const bool free = kind == "free";
        const std::vector<double> values = free ? list("phi0_deg") : list("omega_hat");
        for (double v : values) {
          CampaignCase c = proto;
          c.name = prefix + (free ? "_p" : "_o") + value_text(v);
          toml::table t = unsteady_case(free ? "free_roll" : "constant_rate");
          set_value(t, "flow.alpha_deg", theta_deg);
          toml::table& motion = *t["motion"][node].as_table();
          if (free) {
            c.phi = v * kDeg;
            if (!o.has(key + ".inertia_kg_m2")) throw UsageError(o.where(key + ".kind") + ": set '" + set + "' (free) needs '" + key + ".inertia_kg_m2'");
            motion.insert_or_assign("theta0_deg", v);
            motion.insert_or_assign("inertia_kg_m2", o.number(key + ".inertia_kg_m2"));
            motion.insert_or_assign("coulomb_friction_N_m", number_of("coulomb_friction_N_m"));
            motion.insert_or_assign("viscous_friction_N_m_s", number_of("viscous_friction_N_m_s"));
            motion.insert_or_assign("coupling", text_of("coupling"));
          } else {
            motion.erase("axis");
            motion.insert_or_assign("axis_along_free_stream", true);
            motion.insert_or_assign("rate_hat", v);
          }
          toml::table& time = *t["time"].as_table();
          double dt = 0.0;
          if (o.has(key + ".time_step_s")) {
            dt = o.number(key + ".time_step_s");
            time.erase("steps_per_period");
            time.insert_or_assign("time_step_s", dt);
          } else if (auto given = time["time_step_s"].value<double>()) {
            dt = *given;
          }
          if (o.has(key + ".duration_s")) {
            if (dt <= 0.0) fail(o, key + ".duration_s", "needs a time step: give " + key + ".time_step_s (the base case sets steps_per_period)");
            time.insert_or_assign("steps", static_cast<std::int64_t>(std::llround(o.number(key + ".duration_s") / dt)));
          }
          set_value(t, "output.record_name", c.name);
          c.cost = static_cast<double>(time["steps"].value<std::int64_t>().value_or(1));
          add(c, t, "theta " + value_text(theta_deg) + " deg, " + (free ? "phi0 " + value_text(v) + " deg" : "Omega_hat " + value_text(v)),
              key + (free ? ".phi0_deg" : ".omega_hat"), free ? v : 0.0, dt);
        }
      }
    }
  }
  plan.resolved_toml = o.to_toml();
  return plan;
}

}  // namespace wingrock::cli
