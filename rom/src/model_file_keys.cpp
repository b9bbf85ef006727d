#include "model_file_keys.hpp"

#include <array>

namespace wingrock::rom::detail {

namespace {
constexpr std::array kKeys = {
    KeySpec{"", "kind", KeyType::string, "", "yes", "", "all", "one of polynomial, derivative, lag",
            "Model family."},
    KeySpec{"", "rig", KeyType::table, "", "yes", "", "all", "", "The free-to-roll rig."},
    KeySpec{"", "tables", KeyType::table, "", "when any coefficient is a list; always for lag", "", "all", "",
            "The alpha grid shared by every tabulated coefficient."},
    KeySpec{"", "terms", KeyType::table_array, "", "yes", "", "polynomial", "at least one term",
            "One [[terms]] table per term of the polynomial."},
    KeySpec{"", "coefficients", KeyType::table, "", "yes", "", "derivative, lag", "",
            "The coefficients of the derivative and lag models."},
    KeySpec{"", "static", KeyType::table, "", "yes", "", "lag", "", "The static rolling moment Cl_st(alpha, phi)."},
    KeySpec{"", "fit", KeyType::table, "", "no", "", "all", "any TOML content; not interpreted",
            "Report of the fit that produced the model (written by `wingrock identify`: records used, estimates "
            "with standard errors, correlations, residual statistics). The reader accepts it without "
            "interpreting it and keeps it in the resolved model stored with every output."},

    KeySpec{"rig", "inertia", KeyType::number, "", "yes", "kg m^2", "all", "> 0", "Roll moment of inertia Ixx."},
    KeySpec{"rig", "span", KeyType::number, "", "yes", "m", "all", "> 0",
            "Span b: rolling-moment reference length, also in p_hat = p b / (2 V)."},
    KeySpec{"rig", "area", KeyType::number, "", "yes", "m^2", "all", "> 0", "Reference area S."},
    KeySpec{"rig", "density", KeyType::number, "", "yes", "kg/m^3", "all", "> 0", "Air density rho."},
    KeySpec{"rig", "speed", KeyType::number, "", "yes", "m/s", "all", "> 0", "Free-stream speed V."},
    KeySpec{"rig", "friction_coulomb", KeyType::number, "0", "no", "N m", "all", ">= 0",
            "Coulomb bearing friction F_c; the moment is F_c tanh(p / coulomb_rate_scale)."},
    KeySpec{"rig", "friction_viscous", KeyType::number, "0", "no", "N m s/rad", "all", ">= 0",
            "Viscous bearing friction c_v; the moment is c_v p."},
    KeySpec{"rig", "coulomb_rate_scale", KeyType::number, "0.001", "no", "rad/s", "all", "> 0",
            "Roll rate p_c of the tanh regularisation of Coulomb friction (smooth for Newton and continuation)."},

    KeySpec{"tables", "alpha_deg", KeyType::number_list, "", "when any coefficient is a list; always for lag",
            "deg", "all", "strictly increasing, >= 2 entries",
            "Sting pitch angles of every tabulated coefficient. Outside the grid coefficients are clamped: "
            "end value held, d/dalpha = 0."},
    KeySpec{"tables", "interpolation", KeyType::string, "linear", "no", "", "all", "linear or monotone_cubic",
            "Interpolation over alpha: piecewise linear, or monotone cubic (Fritsch-Carlson / PCHIP, C1)."},

    KeySpec{"terms", "name", KeyType::string, "c_phi<i>_phat<j>[_absphi][_absphat]", "no", "", "polynomial",
            "unique among terms", "Parameter name of the term's coefficient (\".scale\" is appended when tabulated)."},
    KeySpec{"terms", "phi_power", KeyType::integer, "", "yes", "", "polynomial", "integer 0 .. 9",
            "Power i of phi (rad)."},
    KeySpec{"terms", "phat_power", KeyType::integer, "", "yes", "", "polynomial", "integer 0 .. 9",
            "Power j of p_hat."},
    KeySpec{"terms", "coef", KeyType::number_or_list, "", "yes", "", "polynomial",
            "finite; a list has one value per tables.alpha_deg entry", "Coefficient c(alpha) of the term."},
    KeySpec{"terms", "abs_phi", KeyType::boolean, "false", "no", "", "polynomial", "",
            "Multiply the term by |phi|."},
    KeySpec{"terms", "abs_phat", KeyType::boolean, "false", "no", "", "polynomial", "",
            "Multiply the term by |p_hat|."},

    KeySpec{"coefficients", "cl0", KeyType::number_or_list, "0", "no", "", "derivative",
            "finite; a list has one value per tables.alpha_deg entry", "Rolling moment at phi = 0, p = 0."},
    KeySpec{"coefficients", "cl_phi", KeyType::number_or_list, "", "yes", "1/rad", "derivative",
            "finite; a list has one value per tables.alpha_deg entry", "Roll stiffness dCl/dphi."},
    KeySpec{"coefficients", "cl_p", KeyType::number_or_list, "", "yes", "", "derivative, lag",
            "finite; a list has one value per tables.alpha_deg entry",
            "Roll damping dCl/dp_hat (negative is damping)."},
    KeySpec{"coefficients", "tau1", KeyType::number_or_list, "", "yes", "s", "lag",
            "> 0; a list has one value per tables.alpha_deg entry", "Relaxation time of Cl_v."},
    KeySpec{"coefficients", "tau2", KeyType::number_or_list, "0", "no", "s", "lag",
            ">= 0; a list has one value per tables.alpha_deg entry",
            "Time lag of the roll angle seen by the vortices: Cl_st is evaluated at phi - tau2 p."},

    KeySpec{"static", "phi_deg", KeyType::number_list, "", "yes", "deg", "lag", "strictly increasing, >= 2 entries",
            "Roll angles of the static table. In phi each row is a monotone cubic (PCHIP, C1), continued "
            "linearly with its end slope outside the grid."},
    KeySpec{"static", "cl", KeyType::number_matrix, "", "yes", "", "lag",
            "one row per tables.alpha_deg entry, one value per phi_deg entry, finite",
            "Static rolling moment Cl_st(alpha_i, phi_j) = cl[i][j]."},
};
}  // namespace

std::string_view to_string(KeyType type) {
  switch (type) {
    case KeyType::string: return "string";
    case KeyType::number: return "number";
    case KeyType::integer: return "integer";
    case KeyType::boolean: return "boolean";
    case KeyType::number_list: return "list of numbers";
    case KeyType::number_or_list: return "number or list of numbers";
    case KeyType::number_matrix: return "list of lists of numbers";
    case KeyType::table: return "table";
    case KeyType::table_array: return "array of tables";
  }
  return "?";
}

std::span<const KeySpec> model_file_keys() { return kKeys; }

const KeySpec* find_key(std::string_view section, std::string_view key) {
  for (const auto& k : kKeys)
    if (k.section == section && k.key == key) return &k;
  return nullptr;
}

bool used_by(const KeySpec& spec, std::string_view kind) {
  if (spec.families == "all") return true;
  std::string_view f = spec.families;
  while (!f.empty()) {
    const auto comma = f.find(',');
    std::string_view item = f.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    if (item == kind) return true;
    if (comma == std::string_view::npos) break;
    f.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace wingrock::rom::detail
