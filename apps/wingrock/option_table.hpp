#pragma once
// Declared options of an input file (case, and later campaign and pipeline files): every option is
// declared once — key path, type, default (or required), unit, help, constraint — and that one list
// drives loading, validation, the resolved table stored in every output, and the Markdown reference
// (so the documentation cannot drift from the code; SU2's template file did).
//
// Keys are dotted paths, "flow.mach"; a component "*" matches any one name (e.g. "boundary.*.kind",
// one table per mesh patch), and the documentation shows it as "<name>".
// Loading a TOML file checks, in this order, and throws OptionError on the first problem:
//   syntax                          "FILE:LINE:COL: TOML syntax error: ..."
//   unknown keys and tables         "FILE:LINE: unknown key 'flow.mah' (did you mean 'flow.mach'?)"
//   types                           "FILE:LINE: key 'flow.mach': expected a number, got a string"
//   constraints                     "FILE:LINE: key 'flow.mach': expected > 0, got -0.2"
//   required keys                   "FILE: missing required key 'mesh.file' (string: ...)"
// Integers are accepted where numbers are expected; numbers must be finite.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "wingrock/datasets/edit_distance.hpp"

namespace wingrock::cli {

enum class OptionType { number, integer, string, boolean, choice, vector3, number_array };
std::string_view to_string(OptionType type);

// A value: number (double), integer, string or choice (std::string), boolean, vector3 or number array
// (std::vector<double>). monostate = no value (a required or optional option not given).
using OptionValue = std::variant<std::monostate, double, std::int64_t, std::string, bool, std::vector<double>>;

// Numeric range of a number, integer or of every entry of a vector3 / number array.
struct OptionBounds {
  std::optional<double> min, max;
  bool min_exclusive = false, max_exclusive = false;
  bool contains(double value) const;
  std::string text() const;  // "> 0", ">= 1", "<= 90", "in [0, 90]", "in (0, 1]", "" when unbounded
};
OptionBounds greater_than(double v);
OptionBounds at_least(double v);
OptionBounds in_range(double lo, double hi);  // closed

struct OptionSpec {
  std::string key;   // dotted path, "*" matches one name
  OptionType type = OptionType::number;
  OptionValue default_value;  // monostate: required (or optional, below)
  bool optional = false;      // no default and not required: absent from the resolved table unless given
  std::string unit;           // "" for dimensionless
  std::string help;
  OptionBounds bounds;
  std::vector<std::string> choices;  // OptionType::choice
  std::string constraint_text() const;  // bounds or "one of a, b, c"
  bool required() const { return std::holds_alternative<std::monostate>(default_value) && !optional; }
};

// A declared option in one call: with a default (monostate = required), or optional (no default, not
// required: absent from the resolved table unless given).
OptionSpec option_spec(std::string key, OptionType type, OptionValue default_value, std::string unit, std::string help,
                       OptionBounds bounds = {}, std::vector<std::string> choices = {});
OptionSpec optional_option_spec(std::string key, OptionType type, std::string unit, std::string help,
                                OptionBounds bounds = {}, std::vector<std::string> choices = {});

class OptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The options of a file after loading: every declared (non-pattern) option with its value or default,
// and the pattern options that were given, each remembering where it was set.
class ResolvedOptions {
 public:
  struct Entry {
    OptionValue value;
    const OptionSpec* spec = nullptr;
    int line = 0;  // 0 = default, -1 = set by the program (not a default), > 0 = line in the file
  };

  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  bool given(const std::string& key) const;  // set in the file (not a default)
  double number(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  const std::string& string(const std::string& key) const;  // string and choice
  bool boolean(const std::string& key) const;
  const std::vector<double>& numbers(const std::string& key) const;  // vector3 and number array
  // "FILE:LINE" where the key was set, or "FILE" for a default; for error messages of later checks.
  std::string where(const std::string& key) const;
  const std::string& source() const { return source_; }

  // The names that fill the "*" of `pattern` in the given keys (e.g. the patches of "boundary.*.kind").
  std::vector<std::string> names_of(const std::string& pattern) const;
  // Sets a value after loading (e.g. defaults a mesh generator supplies for its patches); `key` must match
  // a declared option and `value` have its type (throws std::logic_error otherwise). `is_default`: the
  // resolved TOML marks it "default" (a default supplied by the program) or not (e.g. a command-line override).
  void set(const std::string& key, OptionValue value, bool is_default = true);
  // Removes an option that does not apply (e.g. the parameters of another mesh generator), so the resolved
  // table shows only what the run used; a removed option reads back as its default. Never given ones.
  void erase(const std::string& key);

  // The resolved table as TOML, every option with its value (defaults included), one table per section in
  // declaration order, with the unit and help as comments; reads back to the same values.
  std::string to_toml() const;
  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  friend class OptionTable;
  const Entry& entry(const std::string& key, std::string_view wanted) const;
  std::string source_;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;  // keys in declaration order (patterns instantiated in the order seen)
  const std::vector<OptionSpec>* specs_ = nullptr;
};

class OptionTable {
 public:
  // Throws std::logic_error for a duplicate key or a default of the wrong type / outside its bounds.
  void declare(OptionSpec spec);
  const std::vector<OptionSpec>& options() const { return specs_; }
  const OptionSpec* find(const std::string& key) const;  // exact or pattern match

  // `source_name` is used in error messages (the path of the file).
  ResolvedOptions load_string(std::string_view text, const std::string& source_name) const;
  ResolvedOptions load_file(const std::filesystem::path& path) const;  // missing/unreadable file: OptionError

  // The option reference as Markdown: one table per section (key, type, default, unit, constraint, help),
  // headed by `section_intro` entries where given (section name -> paragraph).
  std::string markdown(const std::map<std::string, std::string>& section_intro = {}) const;

 private:
  std::vector<OptionSpec> specs_;
};

// Edit distance of the "did you mean" suggestions (one implementation for every input file).
using datasets::edit_distance;

}  // namespace wingrock::cli
