#pragma once
// Shared pieces of the commands: the model file -> rig system, option value parsing (grid ranges,
// integrator settings) and unit conversions between internal SI/radians and what users see.

#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "wingrock/dynamics/rig_system.hpp"
#include "wingrock/dynamics/time_integration.hpp"

namespace wingrock::cli {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct LoadedModel {
  std::unique_ptr<dynamics::RigSystem> system;
  std::string source;         // the path as given
  std::string resolved_toml;  // every default filled in (stored in outputs)
  std::string kind;           // model family
};

// Reads and validates the model file. Throws UsageError: "FILE:LINE: key 'KEY': expected ..." for a
// bad file, "MODEL: file 'x' not found" for a missing one.
LoadedModel load_rig_model(const std::string& path);

// "A:B:N": N evenly spaced values from A to B inclusive; N >= 1, A < B when N > 1, A == B when N = 1.
// Throws UsageError naming `option`.
struct GridRange {
  double start = 0.0, stop = 0.0;
  int count = 0;
  std::vector<double> values(double scale = 1.0) const;
};
GridRange parse_grid_range(const std::string& text, const std::string& option);

// Integrator settings shared by simulate and basins, declared once with their defaults and help.
// Default: ARKODE's explicit Dormand-Prince 5(4) at rtol 1e-5 — a 60 s rig run in ~3 ms, its cycle
// amplitude within 3e-6 relative of an rtol-1e-11 BDF reference (docs/commands/simulate.md); use
// --method bdf for stiff models (e.g. a lag model with a very small time constant).
struct IntegratorSettings {
  std::string method = "erk";
  double relative_tolerance = 1e-5;
  double absolute_tolerance = 1e-9;
  double max_step = 0.0;  // s, 0 = no limit
  void add_options(CLI::App& app);
  // Throws UsageError naming the option when a value is out of range.
  dynamics::IntegratorOptions resolve() const;
};

// Shell-quoted command line for provenance ("wingrock bifurcate m.toml --from 10 ...").
std::string quote_command_line(const std::vector<std::string>& args);

// Shortest round-trip-ish display of a number (%g with 10 digits).
std::string format_number(double value);

// Reads and validates that a value is finite (and > 0 when `positive`). Throws UsageError naming `option`.
void require_finite(double value, const std::string& option, bool positive = false);

}  // namespace wingrock::cli
