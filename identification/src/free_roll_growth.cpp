#include "wingrock/identification/free_roll_growth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <Eigen/Dense>

namespace wingrock::identification {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A least squares polynomial in the scaled abscissa x = (a - centre) / half, with its covariance.
struct Polynomial {
  double centre = 0.0, half = 1.0;
  Eigen::VectorXd c;
  Eigen::MatrixXd covariance;  // sigma^2 (X^T X)^-1; NaN without residual degrees of freedom
  double residual_rms = 0.0;

  Eigen::VectorXd basis(double a) const {
    const double x = (a - centre) / half;
    Eigen::VectorXd b(c.size());
    double p = 1.0;
    for (Eigen::Index k = 0; k < c.size(); ++k, p *= x) b[k] = p;
    return b;
  }
  double value(double a) const { return basis(a).dot(c); }
  double variance(double a) const {
    const Eigen::VectorXd b = basis(a);
    return b.dot(covariance * b);
  }
  double slope(double a) const {  // d/da
    const double x = (a - centre) / half;
    double s = 0.0, p = 1.0;
    for (Eigen::Index k = 1; k < c.size(); ++k, p *= x) s += static_cast<double>(k) * c[k] * p;
    return s / half;
  }
};

Polynomial fit(std::span<const double> a, std::span<const double> y, int degree, double centre, double half) {
  const auto n = static_cast<Eigen::Index>(a.size());
  Polynomial p;
  p.centre = centre;
  p.half = half > 0.0 ? half : 1.0;
  Eigen::MatrixXd X(n, degree + 1);
  Eigen::VectorXd Y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    p.c = Eigen::VectorXd::Zero(degree + 1);
    X.row(i) = p.basis(a[static_cast<std::size_t>(i)]).transpose();
    Y[i] = y[static_cast<std::size_t>(i)];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  p.c = qr.solve(Y);
  const double ssr = (X * p.c - Y).squaredNorm();
  p.residual_rms = std::sqrt(ssr / static_cast<double>(n));
  const Eigen::Index dof = n - (degree + 1);
  const Eigen::MatrixXd inverse = (X.transpose() * X).inverse();
  p.covariance = dof > 0 ? Eigen::MatrixXd(ssr / static_cast<double>(dof) * inverse)
                         : Eigen::MatrixXd::Constant(degree + 1, degree + 1, kNaN);
  return p;
}

}  // namespace

FreeRollGrowth free_roll_growth(std::span<const double> t, std::span<const double> phi, bool release_at_rest) {
  if (t.size() != phi.size())
    throw std::invalid_argument("free_roll_growth: " + std::to_string(t.size()) + " times for " +
                                std::to_string(phi.size()) + " roll angles");
  if (t.size() < 3) throw std::invalid_argument("free_roll_growth: needs at least 3 samples");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(phi[i]))
      throw std::invalid_argument("free_roll_growth: non-finite value at sample " + std::to_string(i));
    if (i > 0 && !(t[i] > t[i - 1]))
      throw std::invalid_argument("free_roll_growth: times do not increase at sample " + std::to_string(i));
  }
  FreeRollGrowth out;
  if (release_at_rest) out.extrema.push_back({t[0], phi[0]});
  for (std::size_t k = 1; k + 1 < phi.size(); ++k) {
    const double a = phi[k - 1], b = phi[k], c = phi[k + 1];
    if (!((b > a && b >= c) || (b < a && b <= c))) continue;
    // The parabola through the three samples (uniform or not): its vertex.
    const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
    const double d0 = (b - a) / h0, d1 = (c - b) / h1;  // slopes at the interval midpoints
    const double curvature = (d1 - d0) / (0.5 * (h0 + h1));  // second derivative
    if (curvature == 0.0) {
      out.extrema.push_back({t[k], b});
      continue;
    }
    // Slope of the parabola at t[k]: d0 + curvature * h0 / 2; the vertex is where it vanishes.
    const double slope_k = d0 + 0.5 * curvature * h0;
    const double s = -slope_k / curvature;
    out.extrema.push_back({t[k] + s, b + slope_k * s + 0.5 * curvature * s * s});
  }
  // A release whose first step does not move (a sample equal to the release) is one extremum, not two.
  if (release_at_rest && out.extrema.size() > 1 && out.extrema[1].phi == out.extrema[0].phi) out.extrema.erase(out.extrema.begin() + 1);
  std::vector<double> swing;
  for (std::size_t k = 0; k + 1 < out.extrema.size(); ++k) swing.push_back(0.5 * std::abs(out.extrema[k + 1].phi - out.extrema[k].phi));
  for (std::size_t k = 0; k + 1 < swing.size(); ++k) {
    if (!(swing[k] > 0.0) || !(swing[k + 1] > 0.0)) continue;
    GrowthPair g;
    g.t = out.extrema[k + 1].t;
    g.amplitude = std::sqrt(swing[k] * swing[k + 1]);
    g.growth = 2.0 * std::log(swing[k + 1] / swing[k]);
    g.period = out.extrema[k + 2].t - out.extrema[k].t;
    out.pairs.push_back(g);
  }
  return out;
}

LimitCycleEstimate estimate_limit_cycle(std::span<const GrowthPair> pairs, int max_degree) {
  if (pairs.size() < 2) throw std::invalid_argument("estimate_limit_cycle: needs at least 2 growth pairs");
  if (max_degree < 1 || max_degree > 3)
    throw std::invalid_argument("estimate_limit_cycle: max_degree must be 1, 2 or 3, got " + std::to_string(max_degree));
  std::vector<double> a, g, period;
  for (const GrowthPair& p : pairs) {
    if (!std::isfinite(p.amplitude) || !std::isfinite(p.growth) || !(p.amplitude > 0.0))
      throw std::invalid_argument("estimate_limit_cycle: a pair with a non-finite or non-positive amplitude");
    a.push_back(p.amplitude);
    g.push_back(p.growth);
    period.push_back(p.period);
  }
  LimitCycleEstimate e;
  e.samples = a.size();
  e.amplitude_min = *std::min_element(a.begin(), a.end());
  e.amplitude_max = *std::max_element(a.begin(), a.end());
  const double range = e.amplitude_max - e.amplitude_min;
  // Distinct amplitudes the data resolve: the occupied tenths of the range (one per tight release cluster).
  std::vector<bool> occupied(10, false);
  for (double v : a) occupied[std::min<std::size_t>(9, static_cast<std::size_t>(range > 0.0 ? 10.0 * (v - e.amplitude_min) / range : 0.0))] = true;
  const int clusters = static_cast<int>(std::count(occupied.begin(), occupied.end(), true));
  e.degree = std::min({max_degree, clusters - 1, static_cast<int>(a.size()) - 1});
  const double centre = 0.5 * (e.amplitude_min + e.amplitude_max), half = 0.5 * range;
  const Polynomial fg = fit(a, g, e.degree, centre, half);
  const Polynomial fp = fit(a, period, std::min(e.degree, 1), centre, half);
  e.residual_rms = fg.residual_rms;
  e.growth_at_min = fg.value(e.amplitude_min);
  e.growth_at_max = fg.value(e.amplitude_max);
  if (e.degree >= 1) {
    // Sign changes of the fitted g on a fine grid over the data range, refined by bisection.
    constexpr int kGrid = 2000;
    double lo = e.amplitude_min, glo = fg.value(lo);
    for (int i = 1; i <= kGrid; ++i) {
      const double hi = e.amplitude_min + range * i / kGrid, ghi = fg.value(hi);
      if ((glo < 0.0) != (ghi < 0.0) || ghi == 0.0) {
        double l = lo, h = hi, gl = glo;
        for (int it = 0; it < 100 && h - l > 1e-14 * std::max(1.0, std::abs(h)); ++it) {
          const double m = 0.5 * (l + h), gm = fg.value(m);
          if ((gm < 0.0) == (gl < 0.0)) {
            l = m;
            gl = gm;
          } else {
            h = m;
          }
        }
        const double root = 0.5 * (l + h), slope = fg.slope(root);
        LimitCycleCrossing x;
        x.amplitude = {root, std::sqrt(fg.variance(root)) / std::abs(slope)};
        const double period_slope = fp.slope(root);
        x.period = {fp.value(root),
                    std::sqrt(fp.variance(root) + period_slope * period_slope * x.amplitude.std * x.amplitude.std)};
        x.stable = slope < 0.0;
        e.crossings.push_back(x);
      }
      lo = hi;
      glo = ghi;
    }
  }
  const bool any_stable = std::any_of(e.crossings.begin(), e.crossings.end(), [](const auto& x) { return x.stable; });
  if (any_stable) e.verdict = "limit_cycle";
  else if (!e.crossings.empty()) e.verdict = "unstable_cycle";
  else e.verdict = (e.degree >= 1 ? e.growth_at_min : fg.c[0]) > 0.0 ? "growing" : "decaying";
  return e;
}

}  // namespace wingrock::identification
