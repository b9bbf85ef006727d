#pragma once
// A manufactured solution of the Euler and Navier-Stokes equations (after Roy, Nelson, Smith & Ober,
// IJNMF 2004, subsonic case: rho0 = 1, u0 = 70, v0 = 90, p0 = 1e5, M ~ 0.35), independent of z with w = 0,
// and its exact source S = div (F - F_v)(W_m) by nested forward-mode dual numbers (exact first and second
// derivatives, no truncation).

#include <array>
#include <cmath>
#include <numbers>

#include "wingrock/fullorder/gas.hpp"

namespace wingrock::fullorder::test {

template <typename T>
struct Dual {
  T v{}, d{};
};
template <typename T> Dual<T> operator+(Dual<T> a, Dual<T> b) { return {a.v + b.v, a.d + b.d}; }
template <typename T> Dual<T> operator-(Dual<T> a, Dual<T> b) { return {a.v - b.v, a.d - b.d}; }
template <typename T> Dual<T> operator-(Dual<T> a) { return {-a.v, -a.d}; }
template <typename T> Dual<T> operator*(Dual<T> a, Dual<T> b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
template <typename T> Dual<T> operator/(Dual<T> a, Dual<T> b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
template <typename T> Dual<T> operator*(double s, Dual<T> a) { return {s * a.v, s * a.d}; }
template <typename T> Dual<T> operator+(double s, Dual<T> a) { return {s + a.v, a.d}; }
inline double sin_(double a) { return std::sin(a); }
inline double cos_(double a) { return std::cos(a); }
template <typename T> Dual<T> sin_(Dual<T> a) { return {sin_(a.v), cos_(a.v) * a.d}; }
template <typename T> Dual<T> cos_(Dual<T> a) { return {cos_(a.v), -1.0 * (sin_(a.v) * a.d)}; }
template <typename T> T constant(double c) { if constexpr (std::is_same_v<T, double>) return c; else return {constant<decltype(T{}.v)>(c), {}}; }

// Primitive fields (rho, u, v, w, p) on the unit square scaled by `length` (m).
template <typename T>
void manufactured(T x, T y, double length, T w[5]) {
  const double pi = std::numbers::pi;
  const T xs = (1.0 / length) * x, ys = (1.0 / length) * y;
  w[0] = 1.0 + (0.15 * sin_(0.75 * pi * xs) + (-0.1) * cos_(1.0 * pi * ys));
  w[1] = 70.0 + (4.0 * sin_(1.6667 * pi * xs) + (-12.0) * cos_(1.5 * pi * ys));
  w[2] = 90.0 + ((-20.0) * cos_(1.5 * pi * xs) + 4.0 * sin_(1.0 * pi * ys));
  w[3] = constant<T>(0.0);
  w[4] = 1.0e5 + ((-3.0e4) * cos_(1.0 * pi * xs) + 2.0e4 * sin_(1.25 * pi * ys));
}

inline FlowVector manufactured_primitive(double x, double y, double length) {
  double w[5];
  manufactured(x, y, length, w);
  return {w[0], w[1], w[2], 0.0, w[4]};
}

// Flux in direction `dir` (0 = x, 1 = y) at (x, y): convective minus (when mu > 0) viscous, constant mu,
// k = cp mu / Pr. T is any scalar type; gradients come from one more level of duals.
template <typename T>
void directional_flux(T x, T y, double length, int dir, const Gas& gas, double mu, T f[5]) {
  using D = Dual<T>;
  T w[5];
  manufactured(x, y, length, w);
  const T un = dir == 0 ? w[1] : w[2];
  const T ke = 0.5 * (w[1] * w[1] + w[2] * w[2]);
  const T rho_e = (1.0 / (gas.gamma - 1.0)) * w[4] + w[0] * ke;
  f[0] = w[0] * un;
  f[1] = w[0] * w[1] * un + (dir == 0 ? w[4] : constant<T>(0.0));
  f[2] = w[0] * w[2] * un + (dir == 1 ? w[4] : constant<T>(0.0));
  f[3] = constant<T>(0.0);
  f[4] = (rho_e + w[4]) * un;
  if (mu <= 0.0) return;
  // Gradients of u, v, T (2-D) by inner duals.
  T grad[3][2];  // [u, v, T][d/dx, d/dy]
  for (int k = 0; k < 2; ++k) {
    const D xd{x, k == 0 ? constant<T>(1.0) : constant<T>(0.0)}, yd{y, k == 1 ? constant<T>(1.0) : constant<T>(0.0)};
    D wd[5];
    manufactured(xd, yd, length, wd);
    const D temperature = wd[4] / ((gas.gas_constant) * wd[0]);
    grad[0][k] = wd[1].d;
    grad[1][k] = wd[2].d;
    grad[2][k] = temperature.d;
  }
  const T div = grad[0][0] + grad[1][1];
  const T txx = mu * (2.0 * grad[0][0]) - (2.0 / 3.0 * mu) * div;
  const T tyy = mu * (2.0 * grad[1][1]) - (2.0 / 3.0 * mu) * div;
  const T txy = mu * (grad[0][1] + grad[1][0]);
  const double k = gas.gamma * gas.gas_constant / (gas.gamma - 1.0) * mu / gas.prandtl;
  const T tn_x = dir == 0 ? txx : txy, tn_y = dir == 0 ? txy : tyy;
  f[1] = f[1] - tn_x;
  f[2] = f[2] - tn_y;
  f[4] = f[4] - (w[1] * tn_x + w[2] * tn_y + k * grad[2][dir]);
}

// div (F - F_v) at (x, y).
inline FlowVector manufactured_source(double x, double y, double length, const Gas& gas, double mu = 0.0) {
  FlowVector s{};
  for (int dir = 0; dir < 2; ++dir) {
    const Dual<double> xd{x, dir == 0 ? 1.0 : 0.0}, yd{y, dir == 1 ? 1.0 : 0.0};
    Dual<double> f[5];
    directional_flux(xd, yd, length, dir, gas, mu, f);
    for (int k = 0; k < 5; ++k) s[k] += f[k].d;
  }
  return s;
}

}  // namespace wingrock::fullorder::test

namespace wingrock::fullorder::test {

// Exact gradients of (u, v, w, T) at (x, y) (rows u, v, w, T; columns d/dx, d/dy, d/dz), by duals.
inline std::array<std::array<double, 3>, 4> manufactured_velocity_temperature_gradient(double x, double y, double length,
                                                                                       const Gas& gas) {
  std::array<std::array<double, 3>, 4> g{};
  for (int k = 0; k < 2; ++k) {
    const Dual<double> xd{x, k == 0 ? 1.0 : 0.0}, yd{y, k == 1 ? 1.0 : 0.0};
    Dual<double> w[5];
    manufactured(xd, yd, length, w);
    const Dual<double> t = w[4] / (gas.gas_constant * w[0]);
    g[0][k] = w[1].d;
    g[1][k] = w[2].d;
    g[3][k] = t.d;
  }
  return g;
}

}  // namespace wingrock::fullorder::test
