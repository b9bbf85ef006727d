#pragma once
// Pure kernels of the lag-model output-error fit, templated on the scalar so that one code path serves
// double evaluation (global search, reports) and ceres::Jet automatic derivatives (polish, covariance).
// Plain arrays and sizes in; no records, options or Ceres problems.

#include <cmath>
#include <cstddef>

#include <ceres/jet.h>

namespace wingrock::identification::lag_detail {

inline double scalar_of(double v) { return v; }
template <class T, int N>
double scalar_of(const ceres::Jet<T, N>& v) {
  return v.a;
}

inline int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

// PCHIP node slope k of (x, y), n >= 2: the same formula as rom::monotone_cubic_slopes (Fritsch–Butland
// weighted harmonic mean inside, SciPy's three-point end formula), so the fitted table is exactly the
// function rom::StaticTable evaluates. Branches on the scalar part; derivatives follow the branch taken.
template <class T>
T pchip_node_slope(const double* x, const T* y, std::size_t n, std::size_t k) {
  using std::abs;
  if (n == 2) return (y[1] - y[0]) / (x[1] - x[0]);
  auto delta = [&](std::size_t j) { return (y[j + 1] - y[j]) / (x[j + 1] - x[j]); };
  if (k == 0 || k == n - 1) {
    const bool first = k == 0;
    const std::size_t j0 = first ? 0 : n - 2, j1 = first ? 1 : n - 3;
    const double h0 = x[j0 + 1] - x[j0], h1 = x[j1 + 1] - x[j1];
    const T d0 = delta(j0), d1 = delta(j1);
    const T d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (sign_of(scalar_of(d)) != sign_of(scalar_of(d0))) return T(0.0);
    if (sign_of(scalar_of(d0)) != sign_of(scalar_of(d1)) && std::abs(scalar_of(d)) > std::abs(3.0 * scalar_of(d0)))
      return 3.0 * d0;
    return d;
  }
  const double hm = x[k] - x[k - 1], hp = x[k + 1] - x[k];
  const T dm = delta(k - 1), dp = delta(k);
  if (sign_of(scalar_of(dm)) * sign_of(scalar_of(dp)) <= 0) return T(0.0);
  const double w1 = 2.0 * hp + hm, w2 = hp + 2.0 * hm;
  return (w1 + w2) / (w1 / dm + w2 / dp);
}

template <class T>
void pchip_slopes(const double* x, const T* y, std::size_t n, T* slopes) {
  for (std::size_t k = 0; k < n; ++k) slopes[k] = pchip_node_slope(x, y, n, k);
}

// Interval i with x[i] <= xq < x[i+1] (clamped to 0 .. n-2), x strictly increasing.
inline std::size_t find_interval(const double* x, std::size_t n, double xq) {
  std::size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (xq < x[mid]) hi = mid;
    else lo = mid;
  }
  return lo;
}

// The PCHIP interpolant of nodes (x, y) with slopes s at xq, continued linearly with the end slope
// outside [x_0, x_{n-1}] (rom::OutOfRange::extrapolate_linear). The Hermite basis is evaluated at the
// scalar part of xq; the dependence on xq is added by the chain rule with the interpolant's slope there,
// f(y, xq) = f(y, xq.a) + f_x(y.a, xq.a) (xq - xq.a), which is exact to first order (all a Jet carries).
template <class T>
T pchip_evaluate(const double* x, const T* y, const T* s, std::size_t n, const T& xq) {
  const double xs = scalar_of(xq);
  if (xs <= x[0] || xs >= x[n - 1]) {
    const std::size_t e = xs <= x[0] ? 0 : n - 1;
    return y[e] + s[e] * (xq - x[e]);
  }
  const std::size_t i = find_interval(x, n, xs);
  const double h = x[i + 1] - x[i];
  const double t = (xs - x[i]) / h, t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = (t3 - 2 * t2 + t) * h, h01 = -2 * t3 + 3 * t2, h11 = (t3 - t2) * h;
  const double g00 = (6 * t2 - 6 * t) / h, g10 = 3 * t2 - 4 * t + 1, g01 = (-6 * t2 + 6 * t) / h, g11 = 3 * t2 - 2 * t;
  const T value = h00 * y[i] + h10 * s[i] + h01 * y[i + 1] + h11 * s[i + 1];
  const double slope = g00 * scalar_of(y[i]) + g10 * scalar_of(s[i]) + g01 * scalar_of(y[i + 1]) + g11 * scalar_of(s[i + 1]);
  return value + slope * (xq - xs);
}

// One exact step of tau1 dx/dt + x = u(t) over [t_k, t_k + h] for u linear from u0 to u1:
//   x_{k+1} = a (x_k - u0) + u1 - (u1 - u0) (tau1 / h) (1 - a),   a = exp(-h / tau1),
// with 1 - a = -expm1(-h / tau1) (accurate for h << tau1).
template <class T>
T lag_step(const T& x, const T& u0, const T& u1, double h, const T& tau1) {
  using std::exp;
  using std::expm1;
  const T r = -h / tau1;
  const T a = exp(r);
  const T one_minus_a = -expm1(r);
  return a * (x - u0) + u1 - (u1 - u0) * (tau1 / h) * one_minus_a;
}

// Robust losses applied per sample through the residual, r -> sign(r) sqrt(rho(r^2)), so that the sum
// of squares of the transformed residuals is sum rho(r_i^2) (a Ceres LossFunction would act on the
// squared norm of a whole record's residual block instead). c = scale, rho as in Ceres:
//   huber  rho(s) = s for s <= c^2, 2 c sqrt(s) - c^2 beyond;   cauchy rho(s) = c^2 log(1 + s / c^2).
enum class RobustLoss { none, huber, cauchy };

template <class T>
T robust_residual(const T& r, RobustLoss loss, double c) {
  using std::abs;
  using std::log1p;
  using std::sqrt;
  const double rs = scalar_of(r);
  switch (loss) {
    case RobustLoss::none:
      return r;
    case RobustLoss::huber: {
      if (std::abs(rs) <= c) return r;
      const T magnitude = sqrt(2.0 * c * (rs > 0 ? r : -r) - c * c);
      return rs > 0 ? magnitude : -magnitude;
    }
    case RobustLoss::cauchy: {
      // sqrt(log1p(r^2/c^2)) c ~ |r| near 0, where the sqrt's derivative is singular: use r itself.
      if (std::abs(rs) < 1e-6 * c) return r;
      const T magnitude = c * sqrt(log1p(r * r / (c * c)));
      return rs > 0 ? magnitude : -magnitude;
    }
  }
  return r;
}

}  // namespace wingrock::identification::lag_detail
