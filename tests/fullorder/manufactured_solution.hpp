#pragma once
// A manufactured solution of the Euler equations (after Roy, Nelson, Smith & Ober, IJNMF 2004, subsonic
// case: rho0 = 1, u0 = 70, v0 = 90, p0 = 1e5, M ~ 0.35), independent of z with w = 0, and its exact source
// S = div F(W_m) by forward-mode dual numbers (exact derivatives, no truncation).

#include <cmath>
#include <numbers>

#include "wingrock/fullorder/gas.hpp"

namespace wingrock::fullorder::test {

struct Dual {
  double v = 0.0, d = 0.0;
};
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
inline Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual operator*(double s, Dual a) { return {s * a.v, s * a.d}; }
inline Dual operator+(double s, Dual a) { return {s + a.v, a.d}; }
inline Dual sin(Dual a) { return {std::sin(a.v), std::cos(a.v) * a.d}; }
inline Dual cos(Dual a) { return {std::cos(a.v), -std::sin(a.v) * a.d}; }
inline double sin(double a) { return std::sin(a); }
inline double cos(double a) { return std::cos(a); }

// Primitive fields on the unit square scaled by L (m).
template <typename T>
void manufactured(T x, T y, double length, T w[5]) {
  const double pi = std::numbers::pi;
  const T xs = (1.0 / length) * x, ys = (1.0 / length) * y;
  w[0] = 1.0 + 0.15 * sin(0.75 * pi * xs) + (-0.1) * cos(1.0 * pi * ys);
  w[1] = 70.0 + 4.0 * sin(1.6667 * pi * xs) + (-12.0) * cos(1.5 * pi * ys);
  w[2] = 90.0 + (-20.0) * cos(1.5 * pi * xs) + 4.0 * sin(1.0 * pi * ys);
  w[3] = T{} * x;  // zero, typed
  w[4] = 1.0e5 + (-3.0e4) * cos(1.0 * pi * xs) + 2.0e4 * sin(1.25 * pi * ys);
}

inline FlowVector manufactured_primitive(double x, double y, double length) {
  double w[5];
  manufactured(x, y, length, w);
  return {w[0], w[1], w[2], 0.0, w[4]};
}

// div F at (x, y): d/dx of the x-flux + d/dy of the y-flux (the z-flux is z-independent).
inline FlowVector manufactured_source(double x, double y, double length, double gamma) {
  FlowVector s{};
  for (int dir = 0; dir < 2; ++dir) {
    const Dual xd{x, dir == 0 ? 1.0 : 0.0}, yd{y, dir == 1 ? 1.0 : 0.0};
    Dual w[5];
    manufactured(xd, yd, length, w);
    const Dual un = dir == 0 ? w[1] : w[2];
    const Dual ke = 0.5 * (w[1] * w[1] + w[2] * w[2]);
    const Dual rho_e = (1.0 / (gamma - 1.0)) * w[4] + w[0] * ke;
    const Dual f[5] = {w[0] * un, w[0] * w[1] * un + (dir == 0 ? w[4] : Dual{}), w[0] * w[2] * un + (dir == 1 ? w[4] : Dual{}),
                       Dual{}, (rho_e + w[4]) * un};
    for (int k = 0; k < 5; ++k) s[k] += f[k].d;
  }
  return s;
}

}  // namespace wingrock::fullorder::test
