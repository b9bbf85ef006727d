#include "wingrock/rom/model_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "model_file_keys.hpp"
#include "wingrock/rom/derivative_model.hpp"
#include "wingrock/rom/lag_model.hpp"
#include "wingrock/rom/polynomial_model.hpp"

namespace wingrock::rom {

namespace {

using detail::KeySpec;
using detail::KeyType;

constexpr double kDeg = std::numbers::pi / 180.0;

// A coefficient as written in the file (degrees stay degrees): kept to rebuild the resolved TOML exactly.
struct CoefData {
  bool is_list = false;
  double scalar = 0.0;
  std::vector<double> list;
  int line = 0;
};

struct TermData {
  std::string name;
  int phi_power = 0, phat_power = 0;
  bool abs_phi = false, abs_phat = false;
  CoefData coef;
};

struct FileData {
  std::string kind;
  RigParameters rig;
  bool has_alpha = false;
  std::vector<double> alpha_deg;
  Interpolation interpolation = Interpolation::linear;
  std::vector<TermData> terms;
  CoefData cl0, cl_phi, cl_p, tau1, tau2;
  std::vector<double> phi_deg;
  std::vector<std::vector<double>> static_cl;
  std::optional<toml::table> fit;  // [fit]: carried through to resolved_toml, never interpreted
};

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "a list";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

double parse_default_number(std::string_view text) {
  double v = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), v);
  return v;
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(int line, const std::string& key, const std::string& message) const {
    throw ModelFileError(source_, line, key, message);
  }

  static std::string path(std::string_view section, std::string_view key) {
    return section.empty() ? std::string(key) : std::string(section) + "." + std::string(key);
  }

  // Every key of `table` must be declared for `section` and used by `kind`.
  void check_keys(const toml::table& table, std::string_view section, std::string_view label,
                  std::string_view kind) const {
    for (auto&& [k, v] : table) {
      const std::string name(k.str());
      const KeySpec* spec = detail::find_key(section, name);
      const std::string full = label.empty() ? name : std::string(label) + "." + name;
      if (!spec) {
        std::string known;
        for (const auto& s : detail::model_file_keys())
          if (s.section == section && detail::used_by(s, kind)) known += (known.empty() ? "" : ", ") + std::string(s.key);
        fail(line_of(v), full, "unknown key (expected one of: " + known + ")");
      }
      if (!kind.empty() && !detail::used_by(*spec, kind))
        fail(line_of(v), full, "not used by kind '" + std::string(kind) + "' (used by: " + std::string(spec->families) + ")");
    }
  }

  double number(const toml::node& node, const std::string& key) const {
    double v = 0.0;
    if (auto i = node.as_integer()) v = static_cast<double>(i->get());
    else if (auto f = node.as_floating_point()) v = f->get();
    else fail(line_of(node), key, "wrong type: expected a number, got " + type_name(node));
    if (!std::isfinite(v)) fail(line_of(node), key, "expected a finite number, got " + std::to_string(v));
    return v;
  }

  std::vector<double> number_list(const toml::node& node, const std::string& key) const {
    const toml::array* a = node.as_array();
    if (!a) fail(line_of(node), key, "wrong type: expected a list of numbers, got " + type_name(node));
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) out.push_back(number((*a)[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

  void strictly_increasing(const std::vector<double>& v, const toml::node& node, const std::string& key) const {
    if (v.size() < 2) fail(line_of(node), key, "expected at least 2 entries, got " + std::to_string(v.size()));
    for (std::size_t i = 1; i < v.size(); ++i)
      if (!(v[i] > v[i - 1]))
        fail(line_of(node), key, "grid not strictly increasing: entry " + std::to_string(i) + " (" +
                                     std::to_string(v[i]) + ") <= entry " + std::to_string(i - 1) + " (" +
                                     std::to_string(v[i - 1]) + ")");
  }

  // A declared key of `table`: its node, or nullptr when absent (a missing required key fails here).
  const toml::node* get(const toml::table& table, std::string_view section, std::string_view key,
                        std::string_view label, bool required) const {
    const toml::node* n = table.get(key);
    if (!n && required) {
      const KeySpec* spec = detail::find_key(section, key);
      fail(&table == root_ ? 0 : line_of(table), path(label, key),
           "missing key (expected " + std::string(detail::to_string(spec->type)) +
               (spec->unit.empty() ? "" : " in " + std::string(spec->unit)) + ")");
    }
    return n;
  }

  double number_key(const toml::table& table, std::string_view section, std::string_view key) const {
    const KeySpec* spec = detail::find_key(section, key);
    const bool required = spec->default_text.empty();
    const toml::node* n = get(table, section, key, section, required);
    return n ? number(*n, path(section, key)) : parse_default_number(spec->default_text);
  }

  CoefData coefficient(const toml::table& table, std::string_view section, std::string_view key,
                       const std::string& label, const FileData& data) const {
    const KeySpec* spec = detail::find_key(section, key);
    const toml::node* n = get(table, section, key, label, spec->default_text.empty());
    CoefData c;
    if (!n) {
      c.scalar = parse_default_number(spec->default_text);
      return c;
    }
    const std::string full = path(label, key);
    c.line = line_of(*n);
    if (n->is_array()) {
      c.is_list = true;
      c.list = number_list(*n, full);
      if (!data.has_alpha) fail(c.line, full, "a list needs the grid tables.alpha_deg, which is missing");
      if (c.list.size() != data.alpha_deg.size())
        fail(c.line, full, "table of wrong length: expected " + std::to_string(data.alpha_deg.size()) +
                               " values (one per tables.alpha_deg entry), got " + std::to_string(c.list.size()));
    } else if (n->is_number()) {
      c.scalar = number(*n, full);
    } else {
      fail(c.line, full, "wrong type: expected a number or a list of numbers, got " + type_name(*n));
    }
    return c;
  }

  void coefficient_sign(const CoefData& c, const std::string& key, bool strict) const {
    auto bad = [&](double v) { return strict ? !(v > 0.0) : !(v >= 0.0); };
    const std::string want = strict ? "> 0" : ">= 0";
    if (!c.is_list && bad(c.scalar)) fail(c.line, key, "expected a value " + want + ", got " + std::to_string(c.scalar));
    for (std::size_t i = 0; i < c.list.size(); ++i)
      if (bad(c.list[i]))
        fail(c.line, key, "expected values " + want + ", entry " + std::to_string(i) + " is " + std::to_string(c.list[i]));
  }

  const toml::table& section_table(const toml::table& root, std::string_view name) const {
    const toml::node* n = root.get(name);
    if (!n) fail(0, std::string(name), "missing table [" + std::string(name) + "]");
    if (!n->is_table()) fail(line_of(*n), std::string(name), "wrong type: expected a table, got " + type_name(*n));
    return *n->as_table();
  }

  FileData read(const toml::table& root) {
    root_ = &root;
    FileData d;
    check_keys(root, "", "", "");
    const toml::node* kind = get(root, "", "kind", "", true);
    if (!kind->is_string()) fail(line_of(*kind), "kind", "wrong type: expected a string, got " + type_name(*kind));
    d.kind = kind->as_string()->get();
    if (d.kind != "polynomial" && d.kind != "derivative" && d.kind != "lag")
      fail(line_of(*kind), "kind", "unknown kind '" + d.kind + "' (expected one of: polynomial, derivative, lag)");
    check_keys(root, "", "", d.kind);
    if (const toml::node* fn = root.get("fit")) {
      if (!fn->is_table()) fail(line_of(*fn), "fit", "wrong type: expected a table [fit], got " + type_name(*fn));
      d.fit = *fn->as_table();
    }

    const toml::table& rig = section_table(root, "rig");
    check_keys(rig, "rig", "rig", d.kind);
    struct Positive { std::string_view key; double* target; bool strict; };
    const Positive rig_keys[] = {
        {"inertia", &d.rig.inertia, true},           {"span", &d.rig.span, true},
        {"area", &d.rig.area, true},                 {"density", &d.rig.density, true},
        {"speed", &d.rig.speed, true},               {"friction_coulomb", &d.rig.friction_coulomb, false},
        {"friction_viscous", &d.rig.friction_viscous, false}, {"coulomb_rate_scale", &d.rig.coulomb_rate_scale, true}};
    for (const auto& k : rig_keys) {
      *k.target = number_key(rig, "rig", k.key);
      if (k.strict ? !(*k.target > 0.0) : !(*k.target >= 0.0)) {
        const toml::node* n = rig.get(k.key);
        fail(n ? line_of(*n) : line_of(rig), path("rig", k.key),
             std::string("expected a value ") + (k.strict ? "> 0" : ">= 0") + ", got " + std::to_string(*k.target));
      }
    }

    if (const toml::node* tn = root.get("tables")) {
      if (!tn->is_table()) fail(line_of(*tn), "tables", "wrong type: expected a table, got " + type_name(*tn));
      const toml::table& tables = *tn->as_table();
      check_keys(tables, "tables", "tables", d.kind);
      if (const toml::node* a = tables.get("alpha_deg")) {
        d.alpha_deg = number_list(*a, "tables.alpha_deg");
        strictly_increasing(d.alpha_deg, *a, "tables.alpha_deg");
        d.has_alpha = true;
      }
      if (const toml::node* m = tables.get("interpolation")) {
        const auto method = m->is_string() ? parse_interpolation(m->as_string()->get()) : std::nullopt;
        if (!method) fail(line_of(*m), "tables.interpolation", "expected \"linear\" or \"monotone_cubic\"");
        d.interpolation = *method;
      }
    }

    if (d.kind == "polynomial") {
      const toml::node* tn = get(root, "", "terms", "", true);
      const toml::array* terms = tn->as_array();
      if (!terms || !terms->is_array_of_tables())
        fail(line_of(*tn), "terms", "wrong type: expected an array of tables [[terms]], got " + type_name(*tn));
      if (terms->empty()) fail(line_of(*tn), "terms", "expected at least one term");
      std::set<std::string> names;
      for (std::size_t k = 0; k < terms->size(); ++k) {
        const toml::table& t = *(*terms)[k].as_table();
        const std::string label = "terms[" + std::to_string(k) + "]";
        check_keys(t, "terms", label, d.kind);
        TermData term;
        for (auto [key, target] : {std::pair{"phi_power", &term.phi_power}, std::pair{"phat_power", &term.phat_power}}) {
          const toml::node* n = get(t, "terms", key, label, true);
          if (!n->is_integer()) fail(line_of(*n), label + "." + key, "bad power: expected an integer 0 .. 9, got " + type_name(*n));
          const auto v = n->as_integer()->get();
          if (v < 0 || v > 9) fail(line_of(*n), label + "." + key, "bad power: expected an integer 0 .. 9, got " + std::to_string(v));
          *target = static_cast<int>(v);
        }
        for (auto [key, target] : {std::pair{"abs_phi", &term.abs_phi}, std::pair{"abs_phat", &term.abs_phat}}) {
          if (const toml::node* n = t.get(key)) {
            if (!n->is_boolean()) fail(line_of(*n), label + "." + key, "wrong type: expected a boolean, got " + type_name(*n));
            *target = n->as_boolean()->get();
          }
        }
        term.coef = coefficient(t, "terms", "coef", label, d);
        PolynomialTerm probe;
        probe.phi_power = term.phi_power;
        probe.phat_power = term.phat_power;
        probe.abs_phi = term.abs_phi;
        probe.abs_phat = term.abs_phat;
        term.name = default_term_name(probe);
        int name_line = line_of(t);
        if (const toml::node* n = t.get("name")) {
          if (!n->is_string() || n->as_string()->get().empty())
            fail(line_of(*n), label + ".name", "expected a non-empty string");
          term.name = n->as_string()->get();
          name_line = line_of(*n);
        }
        if (!names.insert(term.name).second)
          fail(name_line, label + ".name", "duplicate term name '" + term.name + "' (give the term a unique `name`)");
        d.terms.push_back(std::move(term));
      }
    } else {
      const toml::table& c = section_table(root, "coefficients");
      check_keys(c, "coefficients", "coefficients", d.kind);
      d.cl_p = coefficient(c, "coefficients", "cl_p", "coefficients", d);
      if (d.kind == "derivative") {
        d.cl0 = coefficient(c, "coefficients", "cl0", "coefficients", d);
        d.cl_phi = coefficient(c, "coefficients", "cl_phi", "coefficients", d);
      } else {
        d.tau1 = coefficient(c, "coefficients", "tau1", "coefficients", d);
        coefficient_sign(d.tau1, "coefficients.tau1", true);
        d.tau2 = coefficient(c, "coefficients", "tau2", "coefficients", d);
        coefficient_sign(d.tau2, "coefficients.tau2", false);

        if (!d.has_alpha) fail(0, "tables.alpha_deg", "missing key: the lag model's static table needs the alpha grid");
        const toml::table& s = section_table(root, "static");
        check_keys(s, "static", "static", d.kind);
        const toml::node* pn = get(s, "static", "phi_deg", "static", true);
        d.phi_deg = number_list(*pn, "static.phi_deg");
        strictly_increasing(d.phi_deg, *pn, "static.phi_deg");
        const toml::node* cn = get(s, "static", "cl", "static", true);
        const toml::array* rows = cn->as_array();
        if (!rows) fail(line_of(*cn), "static.cl", "wrong type: expected a list of lists of numbers, got " + type_name(*cn));
        if (rows->size() != d.alpha_deg.size())
          fail(line_of(*cn), "static.cl", "table of wrong length: expected " + std::to_string(d.alpha_deg.size()) +
                                              " rows (one per tables.alpha_deg entry), got " + std::to_string(rows->size()));
        for (std::size_t i = 0; i < rows->size(); ++i) {
          const std::string key = "static.cl[" + std::to_string(i) + "]";
          std::vector<double> row = number_list((*rows)[i], key);
          if (row.size() != d.phi_deg.size())
            fail(line_of((*rows)[i]), key, "table of wrong length: expected " + std::to_string(d.phi_deg.size()) +
                                               " values (one per static.phi_deg entry), got " + std::to_string(row.size()));
          d.static_cl.push_back(std::move(row));
        }
      }
    }
    return d;
  }

 private:
  std::string source_;
  const toml::table* root_ = nullptr;  // missing top-level keys have no line (0)
};

AlphaCoefficient build_coefficient(const CoefData& c, const FileData& d) {
  if (!c.is_list) return AlphaCoefficient::scalar(c.scalar);
  std::vector<double> alpha(d.alpha_deg.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) alpha[i] = d.alpha_deg[i] * kDeg;
  return AlphaCoefficient::table(Table1D(std::move(alpha), c.list, d.interpolation, OutOfRange::clamp));
}

std::unique_ptr<RollModel> build_model(const FileData& d) {
  if (d.kind == "polynomial") {
    std::vector<PolynomialTerm> terms;
    for (const auto& t : d.terms)
      terms.push_back({t.name, t.phi_power, t.phat_power, t.abs_phi, t.abs_phat, build_coefficient(t.coef, d)});
    return std::make_unique<PolynomialModel>(std::move(terms));
  }
  if (d.kind == "derivative")
    return std::make_unique<DerivativeModel>(build_coefficient(d.cl0, d), build_coefficient(d.cl_phi, d),
                                             build_coefficient(d.cl_p, d));
  std::vector<double> alpha(d.alpha_deg.size()), phi(d.phi_deg.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) alpha[i] = d.alpha_deg[i] * kDeg;
  for (std::size_t i = 0; i < phi.size(); ++i) phi[i] = d.phi_deg[i] * kDeg;
  return std::make_unique<LagModel>(StaticTable(std::move(alpha), std::move(phi), d.static_cl, d.interpolation),
                                    build_coefficient(d.cl_p, d), build_coefficient(d.tau1, d),
                                    build_coefficient(d.tau2, d));
}

// Shortest text that reads back to the same double.
std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string format_list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
  return s + "]";
}

std::string format_coef(const CoefData& c) { return c.is_list ? format_list(c.list) : format_number(c.scalar); }

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string resolved_toml(const FileData& d, const std::string& source) {
  std::ostringstream o;
  o << "# Model resolved by wingrock from " << source << " (every default filled in)\n";
  o << "kind = " << quoted(d.kind) << "\n\n[rig]\n";
  o << "inertia = " << format_number(d.rig.inertia) << "\n";
  o << "span = " << format_number(d.rig.span) << "\n";
  o << "area = " << format_number(d.rig.area) << "\n";
  o << "density = " << format_number(d.rig.density) << "\n";
  o << "speed = " << format_number(d.rig.speed) << "\n";
  o << "friction_coulomb = " << format_number(d.rig.friction_coulomb) << "\n";
  o << "friction_viscous = " << format_number(d.rig.friction_viscous) << "\n";
  o << "coulomb_rate_scale = " << format_number(d.rig.coulomb_rate_scale) << "\n\n[tables]\n";
  if (d.has_alpha) o << "alpha_deg = " << format_list(d.alpha_deg) << "\n";
  o << "interpolation = " << quoted(std::string(to_string(d.interpolation))) << "\n";
  if (d.kind == "polynomial") {
    for (const auto& t : d.terms) {
      o << "\n[[terms]]\nname = " << quoted(t.name) << "\nphi_power = " << t.phi_power
        << "\nphat_power = " << t.phat_power << "\nabs_phi = " << (t.abs_phi ? "true" : "false")
        << "\nabs_phat = " << (t.abs_phat ? "true" : "false") << "\ncoef = " << format_coef(t.coef) << "\n";
    }
  } else if (d.kind == "derivative") {
    o << "\n[coefficients]\ncl0 = " << format_coef(d.cl0) << "\ncl_phi = " << format_coef(d.cl_phi)
      << "\ncl_p = " << format_coef(d.cl_p) << "\n";
  } else {
    o << "\n[coefficients]\ncl_p = " << format_coef(d.cl_p) << "\ntau1 = " << format_coef(d.tau1)
      << "\ntau2 = " << format_coef(d.tau2) << "\n\n[static]\nphi_deg = " << format_list(d.phi_deg) << "\ncl = [\n";
    for (const auto& row : d.static_cl) o << "  " << format_list(row) << ",\n";
    o << "]\n";
  }
  if (d.fit) {
    toml::table wrapper;
    wrapper.insert("fit", *d.fit);
    o << "\n" << toml::toml_formatter(wrapper) << "\n";
  }
  return o.str();
}

}  // namespace

ModelDefinition parse_model(const std::string& toml_text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw ModelFileError(source_name, static_cast<int>(e.source().begin.line), "(syntax)",
                         "TOML syntax error: " + std::string(e.description()));
  }
  Reader reader(source_name);
  const FileData data = reader.read(root);
  ModelDefinition def;
  def.rig = data.rig;
  def.model = build_model(data);
  def.source = source_name;
  def.resolved_toml = resolved_toml(data, source_name);
  return def;
}

ModelDefinition load_model_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelFileError(path.string(), 0, "(file)", "cannot open the model file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_model(text.str(), path.string());
}

}  // namespace wingrock::rom
