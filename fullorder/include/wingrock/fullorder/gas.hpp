#pragma once
// The calorically perfect gas of the flow solver and its state vectors (pure functions, no mesh).
//   conservative U = (rho, rho u, rho v, rho w, rho E),  primitive W = (rho, u, v, w, p),
//   p = (gamma - 1) (rho E - rho |u|^2 / 2),  H = E + p / rho,  c^2 = gamma p / rho.
// SI units throughout (kg/m^3, m/s, Pa, J/kg).

#include <array>
#include <cmath>

namespace wingrock::fullorder {

inline constexpr int kFlowVariables = 5;
using FlowVector = std::array<double, kFlowVariables>;

struct Gas {
  double gamma = 1.4;
  double gas_constant = 287.058;  // J/(kg K), dry air
  double prandtl = 0.72;
  double prandtl_turbulent = 0.9;
  // Sutherland's law mu(T) = mu_ref (T/T_ref)^1.5 (T_ref + S)/(T + S), or a constant viscosity when
  // constant_viscosity > 0 (verification cases)
  double constant_viscosity = 0.0;  // Pa s; 0 = Sutherland
  double mu_ref = 1.716e-5;  // Pa s
  double t_ref = 273.15;     // K
  double sutherland = 110.4; // K
};

inline FlowVector conservative_from_primitive(const FlowVector& w, double gamma) {
  const double kinetic = 0.5 * w[0] * (w[1] * w[1] + w[2] * w[2] + w[3] * w[3]);
  return {w[0], w[0] * w[1], w[0] * w[2], w[0] * w[3], w[4] / (gamma - 1.0) + kinetic};
}

inline FlowVector primitive_from_conservative(const FlowVector& u, double gamma) {
  const double rho = u[0];
  const double vx = u[1] / rho, vy = u[2] / rho, vz = u[3] / rho;
  const double p = (gamma - 1.0) * (u[4] - 0.5 * rho * (vx * vx + vy * vy + vz * vz));
  return {rho, vx, vy, vz, p};
}

inline double sound_speed(const FlowVector& w, double gamma) { return std::sqrt(gamma * w[4] / w[0]); }

inline double sutherland_viscosity(const Gas& gas, double temperature) {
  const double t = temperature / gas.t_ref;  // t^1.5 as t sqrt(t): pow was 6 % of a RANS iteration
  return gas.mu_ref * t * std::sqrt(t) * (gas.t_ref + gas.sutherland) / (temperature + gas.sutherland);
}

// Physical (Euler) flux through a face with unit normal n moving with normal speed vn_grid (ALE):
//   F = (rho q, rho u q + p n, rho v q + p n_y, rho w q + p n_z, rho H q + p vn_grid),  q = u.n - vn_grid.
inline FlowVector euler_flux(const FlowVector& w, const std::array<double, 3>& n, double vn_grid, double gamma) {
  const double un = w[1] * n[0] + w[2] * n[1] + w[3] * n[2];
  const double q = un - vn_grid;
  const double rho_e = w[4] / (gamma - 1.0) + 0.5 * w[0] * (w[1] * w[1] + w[2] * w[2] + w[3] * w[3]);
  return {w[0] * q, w[0] * w[1] * q + w[4] * n[0], w[0] * w[2] * q + w[4] * n[1], w[0] * w[3] * q + w[4] * n[2],
          (rho_e + w[4]) * q + w[4] * vn_grid};
}

}  // namespace wingrock::fullorder
