#include "wingrock/campaign_plan.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "wingrock/command_context.hpp"
#include "wingrock/solve_case.hpp"

namespace wingrock::cli {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

OptionSpec spec(std::string key, OptionType type, OptionValue def, std::string unit, std::string help,
                OptionBounds bounds = {}, std::vector<std::string> choices = {}) {
  OptionSpec s;
  s.key = std::move(key);
  s.type = type;
  s.default_value = std::move(def);
  s.unit = std::move(unit);
  s.help = std::move(help);
  s.bounds = bounds;
  s.choices = std::move(choices);
  return s;
}

OptionSpec optional_spec(std::string key, OptionType type, std::string unit, std::string help, OptionBounds bounds = {}) {
  OptionSpec s = spec(std::move(key), type, {}, std::move(unit), std::move(help), bounds);
  s.optional = true;
  return s;
}

OptionTable make_table() {
  using T = OptionType;
  OptionTable t;
  t.declare(spec("campaign.description", T::string, std::string(), "", "what the campaign is for (stored in the campaign store)"));
  t.declare(spec("campaign.base_case", T::string, {}, "",
                 "the `wingrock solve` case file every case starts from (mesh, flow, numerics), relative to this file"));
  t.declare(spec("campaign.directory", T::string, std::string("campaign"), "",
                 "output folder (cases/, campaign.h5), relative to this file; `--out` overrides it"));
  t.declare(spec("set.*.kind", T::choice, {}, "", "what each case of the set runs", {}, {"static"}));
  t.declare(optional_spec("set.*.theta_deg", T::number_array, "deg",
                          "sting pitch angles theta (the angle of attack at phi = 0)", in_range(-90.0, 90.0)));
  t.declare(optional_spec("set.*.phi_deg", T::number_array, "deg", "static: roll angles phi", in_range(-180.0, 180.0)));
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
void set_value(toml::table& root, const std::string& dotted, double value) {
  toml::table* t = &root;
  std::size_t start = 0;
  for (std::size_t dot = dotted.find('.'); dot != std::string::npos; dot = dotted.find('.', start)) {
    const std::string part = dotted.substr(start, dot - start);
    if (!t->contains(part)) t->insert(part, toml::table{});
    t = (*t)[part].as_table();
    if (!t) throw std::logic_error("campaign: '" + part + "' is not a table");
    start = dot + 1;
  }
  t->insert_or_assign(dotted.substr(start), value);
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

CampaignPlan load_campaign(const std::filesystem::path& file) {
  ResolvedOptions o;
  try {
    o = campaign_options().load_file(file);
  } catch (const OptionError& e) {
    throw UsageError(e.what());
  }
  CampaignPlan plan;
  plan.file = file;
  const std::filesystem::path here = file.parent_path();
  const std::filesystem::path dir = o.string("campaign.directory");
  if (dir.empty()) fail(o, "campaign.directory", "expected a folder name, got an empty string");
  plan.directory = dir.is_absolute() ? dir : here / dir;
  plan.description = o.string("campaign.description");
  const std::filesystem::path base = o.string("campaign.base_case");
  plan.base_case = base.is_absolute() ? base : here / base;

  // The base case must load as it is; its text (not its resolved form) is what each case extends, so a
  // case file reads like the base file with the set's values written in.
  try {
    (void)load_solve_case(plan.base_case);
  } catch (const UsageError& e) {
    fail(o, "campaign.base_case", std::string("the base case does not load: ") + e.what());
  }
  toml::table base_table;
  try {
    base_table = toml::parse_file(plan.base_case.string());
  } catch (const toml::parse_error& e) {
    fail(o, "campaign.base_case", std::string("cannot parse the base case: ") + e.what());
  }
  // Paths inside the base case are relative to it; the cases live elsewhere, so make them absolute.
  if (auto* mesh = base_table["mesh"].as_table())
    if (auto file_node = (*mesh)["file"].value<std::string>()) {
      const std::filesystem::path p = *file_node;
      if (!p.is_absolute()) mesh->insert_or_assign("file", std::filesystem::absolute(plan.base_case.parent_path() / p).lexically_normal().string());
    }

  const std::vector<std::string> sets = o.names_of("set.*.kind");
  if (sets.empty()) throw UsageError(file.string() + ": no [set.<name>] table with a kind: the campaign has no cases");
  std::set<std::string> names;
  for (const std::string& set : sets) {
    const std::string key = "set." + set;
    const std::string kind = o.string(key + ".kind");
    for (const std::string& needed : {std::string("theta_deg"), std::string("phi_deg")}) {
      if (!o.has(key + "." + needed)) throw UsageError(o.where(key + ".kind") + ": set '" + set + "' (kind " + kind + ") needs '" + key + "." + needed + "'");
      if (o.numbers(key + "." + needed).empty()) fail(o, key + "." + needed, "expected at least one value");
    }
    for (double theta_deg : o.numbers(key + ".theta_deg"))
      for (double phi_deg : o.numbers(key + ".phi_deg")) {
        CampaignCase c;
        c.set = set;
        c.kind = kind;
        c.theta = theta_deg * kDeg;
        c.phi = phi_deg * kDeg;
        c.name = kind + "_" + set + "_a" + value_text(theta_deg) + "_p" + value_text(phi_deg);
        if (!names.insert(c.name).second) fail(o, key + ".phi_deg", "two cases named '" + c.name + "' (a value is listed twice)");
        // The rolled wing posed through the free stream (docs/conventions.md).
        const double alpha = std::atan(std::tan(c.theta) * std::cos(c.phi));
        const double beta = std::asin(std::sin(c.theta) * std::sin(c.phi));
        toml::table t = base_table;
        set_value(t, "flow.alpha_deg", alpha / kDeg);
        set_value(t, "flow.beta_deg", beta / kDeg);
        std::ostringstream text;
        text << "# case " << c.name << " of campaign " << file.filename().string() << " (set '" << set
             << "': theta " << value_text(theta_deg) << " deg, phi " << value_text(phi_deg) << " deg)\n"
             << toml::toml_formatter(t) << "\n";
        c.case_toml = text.str();
        plan.cases.push_back(std::move(c));
      }
  }
  plan.resolved_toml = o.to_toml();
  return plan;
}

}  // namespace wingrock::cli
