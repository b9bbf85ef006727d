#include "wingrock/option_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace wingrock::cli {

namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  parts.push_back(part);
  return parts;
}

bool matches(const std::vector<std::string>& pattern, const std::vector<std::string>& path) {
  if (pattern.size() != path.size()) return false;
  for (std::size_t i = 0; i < path.size(); ++i)
    if (pattern[i] != "*" && pattern[i] != path[i]) return false;
  return true;
}

// The path with "*" of `pattern` filled from `path` (same length).
std::string join(const std::vector<std::string>& parts, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) out += (i ? "." : "") + parts[i];
  return out;
}

// Shortest text that reads back exactly (integral values without an exponent), for messages.
std::string format_plain(double v) {
  char buffer[40];
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.0f", v);
    return buffer;
  }
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  for (int digits = 1; digits <= 17; ++digits) {
    char shorter[40];
    std::snprintf(shorter, sizeof shorter, "%.*g", digits, v);
    if (std::strtod(shorter, nullptr) == v) {
      std::snprintf(buffer, sizeof buffer, "%s", shorter);
      break;
    }
  }
  return buffer;
}

// As format_plain, always a TOML float ("1.0", "2.5e-07", "inf", "nan").
std::string format_double(double v) {
  std::string text = format_plain(v);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", c);
          out += esc;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// A TOML key component: bare when it can be, quoted otherwise.
std::string toml_key(const std::string& k) {
  const bool bare = !k.empty() && k.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                                      std::string::npos;
  return bare ? k : toml_string(k);
}

std::string value_text(const OptionValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return format_double(*d);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* s = std::get_if<std::string>(&v)) return toml_string(*s);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* a = std::get_if<std::vector<double>>(&v)) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + format_double((*a)[i]);
    return out + "]";
  }
  return "";
}

std::string node_type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

std::string expected_type(const OptionSpec& spec) {
  switch (spec.type) {
    case OptionType::number: return "a number";
    case OptionType::integer: return "an integer";
    case OptionType::string: return "a string";
    case OptionType::boolean: return "a boolean (true or false)";
    case OptionType::choice: return "a string, one of " + spec.constraint_text().substr(7);
    case OptionType::vector3: return "an array of 3 numbers";
    case OptionType::number_array: return "an array of numbers";
  }
  return "";
}

bool value_has_type(const OptionValue& v, OptionType type) {
  switch (type) {
    case OptionType::number: return std::holds_alternative<double>(v);
    case OptionType::integer: return std::holds_alternative<std::int64_t>(v);
    case OptionType::string:
    case OptionType::choice: return std::holds_alternative<std::string>(v);
    case OptionType::boolean: return std::holds_alternative<bool>(v);
    case OptionType::vector3: return std::holds_alternative<std::vector<double>>(v) && std::get<std::vector<double>>(v).size() == 3;
    case OptionType::number_array: return std::holds_alternative<std::vector<double>>(v);
  }
  return false;
}

// The constraint violated by `v`, or "" (the value has the spec's type).
std::string violation(const OptionSpec& spec, const OptionValue& v) {
  auto number_ok = [&](double x) { return std::isfinite(x) && spec.bounds.contains(x); };
  const std::string want = spec.bounds.text().empty() ? "a finite number" : spec.bounds.text();
  if (const auto* d = std::get_if<double>(&v)) {
    if (!number_ok(*d)) return "expected " + want + ", got " + format_plain(*d);
  } else if (const auto* i = std::get_if<std::int64_t>(&v)) {
    if (!number_ok(static_cast<double>(*i))) return "expected " + want + ", got " + std::to_string(*i);
  } else if (const auto* a = std::get_if<std::vector<double>>(&v)) {
    for (std::size_t k = 0; k < a->size(); ++k)
      if (!number_ok((*a)[k])) return "entry " + std::to_string(k) + ": expected " + want + ", got " + format_plain((*a)[k]);
  } else if (const auto* s = std::get_if<std::string>(&v); s && spec.type == OptionType::choice) {
    if (std::find(spec.choices.begin(), spec.choices.end(), *s) == spec.choices.end())
      return "expected " + spec.constraint_text() + ", got '" + *s + "'";
  }
  return "";
}

std::string type_cell(const OptionSpec& spec) {
  return std::string(to_string(spec.type));
}

std::string markdown_escape(std::string text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string display_key(const std::string& key) {
  std::string out;
  for (const auto& part : split_key(key)) out += (out.empty() ? "" : ".") + (part == "*" ? std::string("<name>") : part);
  return out;
}

}  // namespace

std::string_view to_string(OptionType type) {
  switch (type) {
    case OptionType::number: return "number";
    case OptionType::integer: return "integer";
    case OptionType::string: return "string";
    case OptionType::boolean: return "bool";
    case OptionType::choice: return "choice";
    case OptionType::vector3: return "vector3";
    case OptionType::number_array: return "number array";
  }
  return "";
}

bool OptionBounds::contains(double v) const {
  if (min && (min_exclusive ? !(v > *min) : !(v >= *min))) return false;
  if (max && (max_exclusive ? !(v < *max) : !(v <= *max))) return false;
  return true;
}

std::string OptionBounds::text() const {
  if (min && max)
    return std::string("in ") + (min_exclusive ? "(" : "[") + format_plain(*min) + ", " + format_plain(*max) +
           (max_exclusive ? ")" : "]");
  if (min) return (min_exclusive ? "> " : ">= ") + format_plain(*min);
  if (max) return (max_exclusive ? "< " : "<= ") + format_plain(*max);
  return "";
}

OptionBounds greater_than(double v) { return OptionBounds{v, std::nullopt, true, false}; }
OptionBounds at_least(double v) { return OptionBounds{v, std::nullopt, false, false}; }
OptionBounds in_range(double lo, double hi) { return OptionBounds{lo, hi, false, false}; }

std::string OptionSpec::constraint_text() const {
  if (type == OptionType::choice) {
    std::string names;
    for (const auto& c : choices) names += (names.empty() ? "" : ", ") + c;
    return "one of " + names;
  }
  return bounds.text();
}

// ---------------------------------------------------------------------------------------------------------

bool ResolvedOptions::given(const std::string& key) const {
  const auto it = entries_.find(key);
  return it != entries_.end() && it->second.line > 0;
}

const ResolvedOptions::Entry& ResolvedOptions::entry(const std::string& key, std::string_view wanted) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw std::logic_error("option '" + key + "' has no value (asked for " + std::string(wanted) + ")");
  return it->second;
}

double ResolvedOptions::number(const std::string& key) const {
  const auto& v = entry(key, "a number").value;
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw std::logic_error("option '" + key + "' is not a number");
}

std::int64_t ResolvedOptions::integer(const std::string& key) const {
  const auto& v = entry(key, "an integer").value;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  throw std::logic_error("option '" + key + "' is not an integer");
}

const std::string& ResolvedOptions::string(const std::string& key) const {
  const auto& v = entry(key, "a string").value;
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  throw std::logic_error("option '" + key + "' is not a string");
}

bool ResolvedOptions::boolean(const std::string& key) const {
  const auto& v = entry(key, "a boolean").value;
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  throw std::logic_error("option '" + key + "' is not a boolean");
}

const std::vector<double>& ResolvedOptions::numbers(const std::string& key) const {
  const auto& v = entry(key, "numbers").value;
  if (const auto* a = std::get_if<std::vector<double>>(&v)) return *a;
  throw std::logic_error("option '" + key + "' is not an array");
}

std::string ResolvedOptions::where(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end() || it->second.line <= 0) return source_;
  return source_ + ":" + std::to_string(it->second.line);
}

std::vector<std::string> ResolvedOptions::names_of(const std::string& pattern) const {
  const auto pat = split_key(pattern);
  std::size_t star = pat.size();
  for (std::size_t i = 0; i < pat.size(); ++i)
    if (pat[i] == "*") star = i;
  std::vector<std::string> names;
  if (star == pat.size()) return names;
  for (const auto& key : order_) {
    const auto path = split_key(key);
    if (matches(pat, path) && std::find(names.begin(), names.end(), path[star]) == names.end()) names.push_back(path[star]);
  }
  return names;
}

void ResolvedOptions::set(const std::string& key, OptionValue value, bool is_default) {
  const auto path = split_key(key);
  const OptionSpec* spec = nullptr;
  for (const auto& s : *specs_)
    if (matches(split_key(s.key), path)) spec = &s;
  if (!spec) throw std::logic_error("ResolvedOptions::set: undeclared option '" + key + "'");
  if (spec->type == OptionType::number)
    if (const auto* i = std::get_if<std::int64_t>(&value)) value = static_cast<double>(*i);
  if (!value_has_type(value, spec->type) || !violation(*spec, value).empty())
    throw std::logic_error("ResolvedOptions::set: bad value for '" + key + "'");
  auto& e = entries_[key];
  if (!e.spec) order_.push_back(key);
  e.value = std::move(value);
  e.spec = spec;
  e.line = is_default ? 0 : -1;
}

void ResolvedOptions::erase(const std::string& key) {
  if (given(key)) throw std::logic_error("ResolvedOptions::erase: '" + key + "' was given in the file");
  entries_.erase(key);
  order_.erase(std::remove(order_.begin(), order_.end(), key), order_.end());
}

std::string ResolvedOptions::to_toml() const {
  // Group keys by their table (all components but the last), tables in the order of first appearance.
  // Keys are sorted by declaration order of their spec, patterns instantiated in the order seen.
  std::vector<std::string> keys = order_;
  std::stable_sort(keys.begin(), keys.end(), [&](const std::string& a, const std::string& b) {
    return entries_.at(a).spec < entries_.at(b).spec;  // specs_ is a vector: address order = declaration order
  });
  std::vector<std::pair<std::string, std::vector<std::string>>> tables;
  for (const auto& key : keys) {
    const auto parts = split_key(key);
    std::string table;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      if (i) table += '.';
      table += toml_key(parts[i]);
    }
    auto it = std::find_if(tables.begin(), tables.end(), [&](const auto& t) { return t.first == table; });
    if (it == tables.end()) {
      tables.push_back({table, {}});
      it = tables.end() - 1;
    }
    it->second.push_back(key);
  }
  std::stable_partition(tables.begin(), tables.end(), [](const auto& t) { return t.first.empty(); });
  std::string out;
  for (const auto& [table, table_keys] : tables) {
    if (!table.empty()) {
      if (!out.empty()) out += '\n';
      out.append("[").append(table).append("]\n");
    }
    for (const auto& key : table_keys) {
      const Entry& e = entries_.at(key);
      const auto parts = split_key(key);
      std::string line = toml_key(parts.back()) + " = " + value_text(e.value);
      std::string comment = e.spec->unit;
      if (e.line == 0) comment += (comment.empty() ? "" : ", ") + std::string("default");
      if (!comment.empty()) line += "  # " + comment;
      out += line + "\n";
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------

void OptionTable::declare(OptionSpec spec) {
  for (const auto& s : specs_)
    if (s.key == spec.key) throw std::logic_error("OptionTable: option '" + spec.key + "' declared twice");
  if (spec.type == OptionType::number)
    if (const auto* i = std::get_if<std::int64_t>(&spec.default_value)) spec.default_value = static_cast<double>(*i);
  if (!std::holds_alternative<std::monostate>(spec.default_value)) {
    if (!value_has_type(spec.default_value, spec.type))
      throw std::logic_error("OptionTable: default of '" + spec.key + "' is not a " + std::string(to_string(spec.type)));
    if (const auto problem = violation(spec, spec.default_value); !problem.empty())
      throw std::logic_error("OptionTable: default of '" + spec.key + "': " + problem);
  }
  // Pointers into specs_ are handed out by load_*: reserve generously so declaring never moves them after a
  // load (tables are declared completely before first use).
  if (specs_.capacity() == 0) specs_.reserve(256);
  if (specs_.size() == specs_.capacity()) throw std::logic_error("OptionTable: more than 256 options");
  specs_.push_back(std::move(spec));
}

const OptionSpec* OptionTable::find(const std::string& key) const {
  const auto path = split_key(key);
  const OptionSpec* pattern = nullptr;
  for (const auto& s : specs_) {
    if (s.key == key) return &s;
    if (!pattern && matches(split_key(s.key), path)) pattern = &s;
  }
  return pattern;
}

ResolvedOptions OptionTable::load_file(const std::filesystem::path& path) const {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw OptionError(path.string() + ": file not found");
  if (std::filesystem::is_directory(path, error)) throw OptionError(path.string() + ": is a directory, expected a TOML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw OptionError(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return load_string(text.str(), path.string());
}

ResolvedOptions OptionTable::load_string(std::string_view text, const std::string& source) const {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw OptionError(source + ":" + std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column) +
                      ": TOML syntax error: " + std::string(e.description()));
  }
  ResolvedOptions resolved;
  resolved.source_ = source;
  resolved.specs_ = &specs_;
  std::vector<std::vector<std::string>> spec_paths;
  for (const auto& s : specs_) spec_paths.push_back(split_key(s.key));

  auto fail = [&](const toml::node& node, const std::string& message) -> void {
    throw OptionError(source + ":" + std::to_string(node.source().begin.line) + ": " + message);
  };
  auto suggestion = [&](const std::vector<std::string>& path, bool is_table) {
    // The closest declared key (or table), with "*" filled from the path.
    std::string best;
    std::size_t best_distance = std::string::npos;
    const std::string wanted = join(path, path.size());
    for (const auto& sp : spec_paths) {
      std::vector<std::string> filled = sp;
      for (std::size_t i = 0; i < filled.size() && i < path.size(); ++i)
        if (filled[i] == "*") filled[i] = path[i];
      const std::size_t length = is_table ? std::min(path.size(), filled.size() - 1) : filled.size();
      if (length == 0) continue;
      const std::string candidate = join(filled, length);
      const std::size_t d = edit_distance(wanted, candidate);
      if (d < best_distance) {
        best_distance = d;
        best = candidate;
      }
    }
    if (best.empty() || best_distance > std::max<std::size_t>(3, wanted.size() / 3)) return std::string();
    return " (did you mean '" + best + "'?)";
  };
  // A table on `path` is allowed when some spec has it as a proper prefix.
  auto table_declared = [&](const std::vector<std::string>& path) {
    for (const auto& sp : spec_paths) {
      if (sp.size() <= path.size()) continue;
      bool ok = true;
      for (std::size_t i = 0; i < path.size() && ok; ++i) ok = sp[i] == "*" || sp[i] == path[i];
      if (ok) return true;
    }
    return false;
  };

  auto read_value = [&](const toml::node& node, const OptionSpec& spec, const std::string& key) -> OptionValue {
    const std::string prefix = "key '" + key + "': ";
    auto number_of = [&](const toml::node& n) -> std::optional<double> {
      if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
      if (const auto* f = n.as_floating_point()) return f->get();
      return std::nullopt;
    };
    OptionValue v;
    switch (spec.type) {
      case OptionType::number:
        if (auto x = number_of(node)) v = *x;
        break;
      case OptionType::integer:
        if (const auto* i = node.as_integer()) v = static_cast<std::int64_t>(i->get());
        break;
      case OptionType::string:
      case OptionType::choice:
        if (const auto* s = node.as_string()) v = std::string(s->get());
        break;
      case OptionType::boolean:
        if (const auto* b = node.as_boolean()) v = b->get();
        break;
      case OptionType::vector3:
      case OptionType::number_array:
        if (const auto* a = node.as_array()) {
          std::vector<double> values;
          for (std::size_t k = 0; k < a->size(); ++k) {
            const auto x = number_of((*a)[k]);
            if (!x) fail(node, prefix + "expected " + expected_type(spec) + ", entry " + std::to_string(k) + " is " + node_type_name((*a)[k]));
            values.push_back(*x);
          }
          if (spec.type == OptionType::vector3 && values.size() != 3)
            fail(node, prefix + "expected an array of 3 numbers, got " + std::to_string(values.size()));
          v = std::move(values);
        }
        break;
    }
    if (std::holds_alternative<std::monostate>(v)) fail(node, prefix + "expected " + expected_type(spec) + ", got " + node_type_name(node));
    if (const auto problem = violation(spec, v); !problem.empty()) fail(node, prefix + problem);
    return v;
  };

  std::vector<std::string> path;
  auto walk = [&](auto&& self, const toml::table& table) -> void {
    for (auto&& [k, node] : table) {
      path.emplace_back(k.str());
      const std::string key = join(path, path.size());
      const OptionSpec* spec = nullptr;
      for (std::size_t i = 0; i < specs_.size() && !spec; ++i)
        if (matches(spec_paths[i], path)) spec = &specs_[i];
      if (spec) {
        if (node.is_table()) fail(node, "key '" + key + "': expected " + expected_type(*spec) + ", got a table");
        ResolvedOptions::Entry e;
        e.value = read_value(node, *spec, key);
        e.spec = spec;
        e.line = static_cast<int>(node.source().begin.line);
        resolved.entries_[key] = std::move(e);
      } else if (const auto* sub = node.as_table(); sub && table_declared(path)) {
        self(self, *sub);
      } else if (!sub && table_declared(path)) {
        fail(node, "key '" + key + "': expected a table ([" + key + "]), got " + node_type_name(node));
      } else {
        fail(node, std::string("unknown ") + (node.is_table() ? "table" : "key") + " '" + key + "'" +
                       suggestion(path, node.is_table()));
      }
      path.pop_back();
    }
  };
  walk(walk, root);

  // Declaration order; defaults for what was not given; required keys.
  for (const auto& spec : specs_) {
    if (spec.key.find('*') != std::string::npos) {
      const auto sp = split_key(spec.key);
      for (const auto& [key, e] : resolved.entries_)
        if (e.spec == &spec && matches(sp, split_key(key))) resolved.order_.push_back(key);
      continue;
    }
    if (resolved.entries_.count(spec.key)) {
      resolved.order_.push_back(spec.key);
    } else if (!std::holds_alternative<std::monostate>(spec.default_value)) {
      resolved.entries_[spec.key] = ResolvedOptions::Entry{spec.default_value, &spec, 0};
      resolved.order_.push_back(spec.key);
    } else if (spec.required()) {
      throw OptionError(source + ": missing required key '" + spec.key + "' (" + std::string(to_string(spec.type)) +
                        (spec.unit.empty() ? "" : ", " + spec.unit) + ": " + spec.help + ")");
    }
  }
  // Pattern instances keep file order (entries_ is a map): reorder them by their line.
  std::stable_sort(resolved.order_.begin(), resolved.order_.end(), [&](const std::string& a, const std::string& b) {
    const auto& ea = resolved.entries_.at(a);
    const auto& eb = resolved.entries_.at(b);
    if (ea.spec != eb.spec) return false;
    return ea.line < eb.line;
  });
  return resolved;
}

std::string OptionTable::markdown(const std::map<std::string, std::string>& section_intro) const {
  std::vector<std::string> sections;
  for (const auto& s : specs_) {
    const auto parts = split_key(s.key);
    const std::string section = parts.size() > 1 ? display_key(join(parts, parts.size() - 1)) : std::string();
    if (std::find(sections.begin(), sections.end(), section) == sections.end()) sections.push_back(section);
  }
  std::string out;
  for (const auto& section : sections) {
    out.append("\n## ");
    if (section.empty()) out.append("Top level");
    else out.append("[").append(section).append("]");
    out.append("\n\n");
    if (const auto it = section_intro.find(section); it != section_intro.end()) out += it->second + "\n\n";
    out += "| key | type | default | unit | constraint | help |\n|---|---|---|---|---|---|\n";
    for (const auto& s : specs_) {
      const auto parts = split_key(s.key);
      const std::string own = parts.size() > 1 ? display_key(join(parts, parts.size() - 1)) : std::string();
      if (own != section) continue;
      std::string default_text = s.required() ? "**required**" : s.optional ? "(none)" : "`";
      if (default_text == "`") default_text.append(value_text(s.default_value)).append("`");
      out += "| `" + (parts.back() == "*" ? std::string("<name>") : parts.back()) + "` | " + type_cell(s) + " | " +
             markdown_escape(default_text) + " | " + markdown_escape(s.unit) + " | " + markdown_escape(s.constraint_text()) +
             " | " + markdown_escape(s.help) + " |\n";
    }
  }
  return out;
}

OptionSpec option_spec(std::string key, OptionType type, OptionValue default_value, std::string unit, std::string help,
                       OptionBounds bounds, std::vector<std::string> choices) {
  OptionSpec s;
  s.key = std::move(key);
  s.type = type;
  s.default_value = std::move(default_value);
  s.unit = std::move(unit);
  s.help = std::move(help);
  s.bounds = bounds;
  s.choices = std::move(choices);
  return s;
}

OptionSpec optional_option_spec(std::string key, OptionType type, std::string unit, std::string help, OptionBounds bounds,
                                std::vector<std::string> choices) {
  OptionSpec s = option_spec(std::move(key), type, {}, std::move(unit), std::move(help), bounds, std::move(choices));
  s.optional = true;
  return s;
}

}  // namespace wingrock::cli
