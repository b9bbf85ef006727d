// Pure pieces of the equation-error fits: family names, term names and the regressors of one sample.

#include <charconv>
#include <cmath>

#include "wingrock/identification/equation_error_fit.hpp"

namespace wingrock::identification {

std::string_view to_string(EquationErrorFamily family) {
  return family == EquationErrorFamily::derivative ? "derivative" : "polynomial";
}

std::optional<EquationErrorFamily> parse_equation_error_family(std::string_view text) {
  if (text == "derivative") return EquationErrorFamily::derivative;
  if (text == "polynomial") return EquationErrorFamily::polynomial;
  return std::nullopt;
}

std::string term_parameter_name(const PolynomialTermSpec& term) {
  std::string name = "c_" + std::to_string(term.phi_power) + "_" + std::to_string(term.phat_power);
  if (term.abs_phi) name += "_absphi";
  if (term.abs_phat) name += "_absphat";
  return name;
}

std::optional<PolynomialTermSpec> parse_term_parameter_name(std::string_view name) {
  if (name.substr(0, 2) != "c_") return std::nullopt;
  name.remove_prefix(2);
  PolynomialTermSpec term;
  auto power = [&](int& target) {
    const auto r = std::from_chars(name.data(), name.data() + name.size(), target);
    if (r.ec != std::errc() || r.ptr == name.data() || target < 0 || target > 9) return false;
    name.remove_prefix(static_cast<std::size_t>(r.ptr - name.data()));
    return true;
  };
  if (!power(term.phi_power) || name.substr(0, 1) != "_") return std::nullopt;
  name.remove_prefix(1);
  if (!power(term.phat_power)) return std::nullopt;
  if (name.substr(0, 7) == "_absphi" && name.substr(0, 8) != "_absphat") {
    term.abs_phi = true;
    name.remove_prefix(7);
  }
  if (name.substr(0, 8) == "_absphat") {
    term.abs_phat = true;
    name.remove_prefix(8);
  }
  if (!name.empty()) return std::nullopt;
  return term;
}

std::vector<PolynomialTermSpec> default_polynomial_terms() {
  return {{1, 0, false, false}, {0, 1, false, false}, {3, 0, false, false}, {2, 1, false, false}, {1, 2, false, false}};
}

std::vector<std::string> equation_error_parameter_names(EquationErrorFamily family,
                                                        std::span<const PolynomialTermSpec> terms) {
  if (family == EquationErrorFamily::derivative) return {"Cl0", "Cl_phi", "Clp"};
  std::vector<std::string> names;
  for (const PolynomialTermSpec& t : terms) names.push_back(term_parameter_name(t));
  return names;
}

void equation_error_regressors(EquationErrorFamily family, std::span<const PolynomialTermSpec> terms, double phi,
                               double phat, std::span<double> out) {
  if (family == EquationErrorFamily::derivative) {
    out[0] = 1.0;
    out[1] = phi;
    out[2] = phat;
    return;
  }
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const PolynomialTermSpec& t = terms[k];
    double x = std::pow(phi, t.phi_power) * std::pow(phat, t.phat_power);
    if (t.abs_phi) x *= std::abs(phi);
    if (t.abs_phat) x *= std::abs(phat);
    out[k] = x;
  }
}

}  // namespace wingrock::identification
