#include "wingrock/rom/model_file_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <toml++/toml.h>

#include "wingrock/rom/derivative_model.hpp"
#include "wingrock/rom/lag_model.hpp"
#include "wingrock/rom/model_file.hpp"
#include "wingrock/rom/polynomial_model.hpp"

namespace wingrock::rom {

namespace {

// The reader's conversion (model_file.cpp): rad = deg * (pi / 180).
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

std::string printf_g(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

// TOML float text that reads back to exactly v: the shortest of %.15g .. %.17g that does (%.17g always
// does), with ".0" added to integral values so the file shows they are numbers of a continuum.
std::string number_text(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("model file writer: non-finite number " + printf_g(v, 17));
  std::string s;
  for (int digits = 15; digits <= 17; ++digits) {
    s = printf_g(v, digits);
    if (std::strtod(s.c_str(), nullptr) == v) break;
  }
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// Shortest text that reads back to v (std::to_chars), in plain notation where that is as short.
std::string shortest_text(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  std::string s(buffer, result.ptr);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string list_text(const std::vector<double>& values, std::string (*format)(double)) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + format(values[i]);
  return s + "]";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (ch == '\n') {
      out += "\\n";
      continue;
    }
    out += ch;
  }
  return out + "\"";
}

// The one [tables] grid and interpolation every tabulated coefficient of the file must share.
class AlphaGrid {
 public:
  void add(const Table1D& table, const std::string& what) {
    if (table.out_of_range() != OutOfRange::clamp)
      throw std::invalid_argument("model file writer: " + what +
                                  " extrapolates beyond its alpha grid; model files clamp coefficients");
    add_grid(table.grid(), table.method(), what);
  }
  void add_grid(const std::vector<double>& grid, Interpolation method, const std::string& what) {
    if (!grid_) {
      grid_ = grid;
      method_ = method;
      first_ = what;
      return;
    }
    if (*grid_ != grid)
      throw std::invalid_argument("model file writer: " + what + " is tabulated on another alpha grid than " + first_ +
                                  " (a model file has one [tables] alpha_deg grid)");
    if (method != method_)
      throw std::invalid_argument("model file writer: " + what + " is interpolated otherwise than " + first_ +
                                  " (a model file has one [tables] interpolation)");
  }
  void add(const AlphaCoefficient& c, const std::string& what) {
    if (c.is_table()) add(*c.tabulated(), what);
  }
  bool empty() const { return !grid_.has_value(); }
  const std::vector<double>& grid() const { return *grid_; }
  Interpolation method() const { return method_; }

 private:
  std::optional<std::vector<double>> grid_;
  Interpolation method_ = Interpolation::linear;
  std::string first_;
};

std::string coefficient_text(const AlphaCoefficient& c) {
  return c.is_table() ? list_text(c.tabulated()->values(), number_text) : number_text(c.scalar_value());
}

void check_fit_toml(const std::string& fit_toml) {
  if (fit_toml.empty()) return;
  toml::table parsed;
  try {
    parsed = toml::parse(fit_toml, std::string_view("fit report"));
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument("model file writer: the fit report is not valid TOML (line " +
                                std::to_string(e.source().begin.line) + "): " + std::string(e.description()));
  }
  for (auto&& [key, node] : parsed)
    if (key.str() != "fit")
      throw std::invalid_argument("model file writer: the fit report defines '" + std::string(key.str()) +
                                  "' outside the table [fit]");
  if (const toml::node* fit = parsed.get("fit"); fit && !fit->is_table())
    throw std::invalid_argument("model file writer: the fit report's 'fit' is not a table");
}

}  // namespace

std::string degrees_text(double radians) {
  if (!std::isfinite(radians)) throw std::invalid_argument("model file writer: non-finite angle");
  for (int digits = 1; digits <= 17; ++digits) {
    const double degrees = std::strtod(printf_g(radians * kDegPerRad, digits).c_str(), nullptr);
    if (degrees * kRadPerDeg == radians) return shortest_text(degrees);
  }
  // No decimal rounding of radians * 180 / pi maps back exactly: try the doubles next to it.
  double up = radians * kDegPerRad, down = up;
  for (int step = 0; step < 8; ++step) {
    up = std::nextafter(up, INFINITY);
    down = std::nextafter(down, -INFINITY);
    if (up * kRadPerDeg == radians) return number_text(up);
    if (down * kRadPerDeg == radians) return number_text(down);
  }
  return number_text(radians * kDegPerRad);
}

std::string model_file_toml(const RigParameters& rig, const RollModel& model, const ModelFileWriteOptions& options) {
  if (const std::string problem = rig.validate(); !problem.empty())
    throw std::invalid_argument("model file writer: rig: " + problem);
  check_fit_toml(options.fit_toml);

  std::ostringstream body;
  AlphaGrid grid;
  const std::string kind(model.kind());
  if (const auto* poly = dynamic_cast<const PolynomialModel*>(&model)) {
    for (const PolynomialTerm& t : poly->terms()) {
      grid.add(t.coef, "term " + t.name);
      body << "\n[[terms]]\nname = " << quoted(t.name) << "\nphi_power = " << t.phi_power
           << "\nphat_power = " << t.phat_power << "\nabs_phi = " << (t.abs_phi ? "true" : "false")
           << "\nabs_phat = " << (t.abs_phat ? "true" : "false") << "\ncoef = " << coefficient_text(t.coef) << "\n";
    }
  } else if (const auto* der = dynamic_cast<const DerivativeModel*>(&model)) {
    grid.add(der->cl0(), "cl0");
    grid.add(der->cl_phi(), "cl_phi");
    grid.add(der->cl_p(), "cl_p");
    body << "\n[coefficients]\ncl0 = " << coefficient_text(der->cl0()) << "\ncl_phi = " << coefficient_text(der->cl_phi())
         << "\ncl_p = " << coefficient_text(der->cl_p()) << "\n";
  } else if (const auto* lag = dynamic_cast<const LagModel*>(&model)) {
    const StaticTable& st = lag->cl_static();
    grid.add_grid(st.alpha_grid(), st.alpha_method(), "the static table");
    grid.add(lag->cl_p(), "cl_p");
    grid.add(lag->tau1(), "tau1");
    grid.add(lag->tau2(), "tau2");
    body << "\n[coefficients]\ncl_p = " << coefficient_text(lag->cl_p()) << "\ntau1 = " << coefficient_text(lag->tau1())
         << "\ntau2 = " << coefficient_text(lag->tau2()) << "\n\n[static]\nphi_deg = "
         << list_text(st.phi_grid(), degrees_text) << "\ncl = [\n";
    for (const Table1D& row : st.rows()) body << "  " << list_text(row.values(), number_text) << ",\n";
    body << "]\n";
  } else {
    throw std::invalid_argument("model file writer: no model-file form for the model family '" + kind + "'");
  }

  std::ostringstream o;
  if (!options.header_comment.empty()) {
    std::istringstream lines(options.header_comment);
    for (std::string line; std::getline(lines, line);) o << (line.empty() ? "#" : "# " + line) << "\n";
    o << "\n";
  }
  o << "kind = " << quoted(kind) << "\n\n[rig]\n";
  o << "inertia = " << number_text(rig.inertia) << "  # kg m^2\n";
  o << "span = " << number_text(rig.span) << "  # m\n";
  o << "area = " << number_text(rig.area) << "  # m^2\n";
  o << "density = " << number_text(rig.density) << "  # kg/m^3\n";
  o << "speed = " << number_text(rig.speed) << "  # m/s\n";
  o << "friction_coulomb = " << number_text(rig.friction_coulomb) << "  # N m\n";
  o << "friction_viscous = " << number_text(rig.friction_viscous) << "  # N m s/rad\n";
  o << "coulomb_rate_scale = " << number_text(rig.coulomb_rate_scale) << "  # rad/s\n";
  if (!grid.empty()) {
    o << "\n[tables]\nalpha_deg = " << list_text(grid.grid(), degrees_text) << "\n";
    o << "interpolation = " << quoted(std::string(to_string(grid.method()))) << "\n";
  }
  o << body.str();
  if (!options.fit_toml.empty()) {
    o << "\n" << options.fit_toml;
    if (options.fit_toml.back() != '\n') o << "\n";
  }
  const std::string text = o.str();
  try {
    (void)parse_model(text, "written model");
  } catch (const ModelFileError& e) {
    throw std::invalid_argument(std::string("model file writer: the written model does not read back: ") + e.what());
  }
  return text;
}

}  // namespace wingrock::rom
