#include "wingrock/identification/static_curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "fourier_least_squares.hpp"

namespace wingrock::identification {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kZeroGrid = 2001;

std::vector<int> powers_of(int degree, bool odd) {
  std::vector<int> powers;
  for (int k = odd ? 1 : 0; k <= degree; k += odd ? 2 : 1) powers.push_back(k);
  return powers;
}

Eigen::VectorXd basis(const std::vector<int>& powers, double x) {
  Eigen::VectorXd g(static_cast<Eigen::Index>(powers.size()));
  for (std::size_t j = 0; j < powers.size(); ++j) g[static_cast<Eigen::Index>(j)] = std::pow(x, powers[j]);
  return g;
}

// d/dphi of the basis at x = phi / scale.
Eigen::VectorXd basis_slope(const std::vector<int>& powers, double x, double scale) {
  Eigen::VectorXd g(static_cast<Eigen::Index>(powers.size()));
  for (std::size_t j = 0; j < powers.size(); ++j)
    g[static_cast<Eigen::Index>(j)] = powers[j] == 0 ? 0.0 : powers[j] * std::pow(x, powers[j] - 1) / scale;
  return g;
}

struct Candidate {
  StaticCurveFit fit;
  double criterion = 0.0;
};

Candidate fit_degree(std::span<const double> phi, std::span<const double> cl, int degree, bool odd, double scale,
                     double ssr_floor) {
  Candidate c;
  StaticCurveFit& f = c.fit;
  f.degree = degree;
  f.odd = odd;
  f.phi_scale = scale;
  f.powers = powers_of(degree, odd);
  const auto n = static_cast<Eigen::Index>(phi.size());
  const auto p = static_cast<Eigen::Index>(f.powers.size());
  Eigen::MatrixXd x(n, p);
  for (Eigen::Index i = 0; i < n; ++i) x.row(i) = basis(f.powers, phi[static_cast<std::size_t>(i)] / scale).transpose();
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(cl.data(), n);
  const detail::LinearLeastSquares ls =
      detail::solve_least_squares(x, y, "static curve (degree " + std::to_string(degree) + ")");
  f.coefficients = ls.coefficients;
  f.covariance = detail::white_covariance(ls, phi.size());
  f.samples = phi.size();
  f.residual_rms = std::sqrt(ls.ssr / static_cast<double>(n));
  f.residual_std = n > p ? std::sqrt(ls.ssr / static_cast<double>(n - p)) : kNaN;
  const double dn = static_cast<double>(n);
  f.bic = dn * std::log(std::max(ls.ssr, ssr_floor) / dn) + static_cast<double>(p) * std::log(dn);
  c.criterion = f.bic;
  return c;
}

void locate_equilibria(StaticCurveFit& f) {
  const double lo = f.phi_min, hi = f.phi_max;
  auto value = [&](double phi) { return basis(f.powers, phi / f.phi_scale).dot(f.coefficients); };
  std::vector<double> zeros;
  double prev_phi = lo, prev = value(lo);
  if (prev == 0.0) zeros.push_back(lo);
  for (int i = 1; i < kZeroGrid; ++i) {
    const double phi = i == kZeroGrid - 1 ? hi : lo + (hi - lo) * i / (kZeroGrid - 1);
    const double v = value(phi);
    if (v == 0.0) {
      zeros.push_back(phi);
    } else if (prev != 0.0 && (v > 0) != (prev > 0)) {
      double a = prev_phi, b = phi, fa = prev;
      for (int it = 0; it < 200 && b - a > 4 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b)); ++it) {
        const double m = 0.5 * (a + b), fm = value(m);
        if (fm == 0.0) {
          a = b = m;
          break;
        }
        if ((fm > 0) == (fa > 0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      zeros.push_back(0.5 * (a + b));
    }
    prev_phi = phi;
    prev = v;
  }
  for (double z : zeros) {
    Equilibrium e;
    e.slope = f.slope(z);
    const Estimate v = f.value(z);
    e.phi = {z, v.std / std::abs(e.slope.value)};
    e.stable = e.slope.value < 0;
    f.equilibria.push_back(e);
  }
}

}  // namespace

std::string StaticCurveOptions::validate() const {
  if (max_degree < 1) return "max_degree must be >= 1";
  if (degree == 0) return "degree must be >= 1 (or < 0 to select it)";
  if (degree > 0 && odd && degree % 2 == 0) return "degree must be odd with odd = true (got " + std::to_string(degree) + ")";
  return {};
}

Estimate StaticCurveFit::value(double phi) const {
  const Eigen::VectorXd g = basis(powers, phi / phi_scale);
  return {g.dot(coefficients), std::sqrt(g.dot(covariance * g))};
}

Estimate StaticCurveFit::slope(double phi) const {
  const Eigen::VectorXd g = basis_slope(powers, phi / phi_scale, phi_scale);
  return {g.dot(coefficients), std::sqrt(g.dot(covariance * g))};
}

StaticCurveFit fit_static_curve(std::span<const double> phi, std::span<const double> cl, const StaticCurveOptions& options) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument("static curve: " + e);
  if (phi.size() != cl.size())
    throw std::invalid_argument("static curve: phi and Cl differ in length (" + std::to_string(phi.size()) + " vs " +
                                std::to_string(cl.size()) + ")");
  if (phi.size() < 2) throw std::invalid_argument("static curve: needs at least 2 points");
  double scale = 0.0, cl_scale = 0.0;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    if (!std::isfinite(phi[i]) || !std::isfinite(cl[i]))
      throw std::invalid_argument("static curve: non-finite value at row " + std::to_string(i));
    scale = std::max(scale, std::abs(phi[i]));
    cl_scale = std::max(cl_scale, std::abs(cl[i]));
  }
  if (!(scale > 0.0)) throw std::invalid_argument("static curve: every point is at phi = 0");
  std::vector<double> sorted(phi.begin(), phi.end());
  std::sort(sorted.begin(), sorted.end());
  const auto distinct = static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  const double ssr_floor = static_cast<double>(phi.size()) * std::pow(1e-13 * std::max(cl_scale, 1e-300), 2);

  std::optional<Candidate> best;
  if (options.degree > 0) {
    if (powers_of(options.degree, options.odd).size() > distinct)
      throw std::invalid_argument("static curve: " + std::to_string(distinct) + " distinct phi values cannot fix degree " +
                                  std::to_string(options.degree));
    best = fit_degree(phi, cl, options.degree, options.odd, scale, ssr_floor);
  } else {
    // Keep one residual degree of freedom so sigma^2 exists.
    for (int d = 1; d <= options.max_degree; d += options.odd ? 2 : 1) {
      const std::size_t p = powers_of(d, options.odd).size();
      if (p > distinct || p + 1 > phi.size()) break;
      Candidate c = fit_degree(phi, cl, d, options.odd, scale, ssr_floor);
      if (!best || c.criterion < best->criterion) best = std::move(c);
    }
    if (!best) throw std::invalid_argument("static curve: too few distinct points for a degree-1 fit with an error estimate");
  }
  StaticCurveFit f = std::move(best->fit);
  f.phi_min = sorted.front();
  f.phi_max = sorted[distinct - 1];
  f.slope_at_zero = f.phi_min <= 0.0 && 0.0 <= f.phi_max ? f.slope(0.0) : Estimate{};
  locate_equilibria(f);
  return f;
}

std::optional<Pitchfork> find_pitchfork(std::span<const double> alpha, std::span<const StaticCurveFit> curves) {
  if (alpha.size() != curves.size()) throw std::invalid_argument("pitchfork: alpha and curves differ in length");
  std::vector<std::size_t> order(alpha.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return alpha[a] < alpha[b]; });
  for (std::size_t j = 0; j + 1 < order.size(); ++j) {
    const std::size_t i1 = order[j], i2 = order[j + 1];
    const Estimate s1 = curves[i1].slope_at_zero, s2 = curves[i2].slope_at_zero;
    if (!(s1.value < 0.0 && s2.value > 0.0)) continue;
    const double a1 = alpha[i1], a2 = alpha[i2], ds = s1.value - s2.value;
    Pitchfork pf;
    pf.alpha_below = a1;
    pf.alpha_above = a2;
    pf.alpha.value = a1 + (a2 - a1) * s1.value / ds;
    pf.alpha.std = std::abs(a2 - a1) *
                   std::sqrt(s2.value * s2.value * s1.std * s1.std + s1.value * s1.value * s2.std * s2.std) / (ds * ds);
    const auto& eq = curves[i2].equilibria;
    if (!eq.empty()) {
      const auto nearest = std::min_element(eq.begin(), eq.end(), [](const Equilibrium& a, const Equilibrium& b) {
        return std::abs(a.phi.value) < std::abs(b.phi.value);
      });
      for (auto it = eq.begin(); it != eq.end(); ++it)
        if (it != nearest) pf.new_equilibria.push_back(*it);
    }
    return pf;
  }
  return std::nullopt;
}

}  // namespace wingrock::identification
