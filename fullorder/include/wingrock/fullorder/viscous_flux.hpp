#pragma once
// Viscous (Navier-Stokes) face flux as a pure kernel, and the face gradient it needs.
//   F_v . n = (0, tau n, (tau u) . n + k grad T . n),   tau = mu (grad u + grad u^T) - 2/3 mu (div u) I,
//   k = cp mu / Pr (+ turbulent parts when given: mu -> mu + mu_t, k -> cp (mu / Pr + mu_t / Pr_t)).
// Sign: the flux leaves the owner, so the residual adds -F_v . n |S| (viscous stresses act against
// the convective flux in R = sum (F_c - F_v) . S).

#include <array>

#include "wingrock/fullorder/gas.hpp"
#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

// Gradients of u, v, w and T on a face (rows: u, v, w, T; columns: d/dx, d/dy, d/dz).
using VelocityTemperatureGradient = std::array<Vec3, 4>;

// Face gradient with the correction along the cell-to-cell direction (the "face-gradient correction"
// that damps odd-even modes): g_f = g_avg + ((phi_R - phi_L) / |d| - g_avg . e) e, e = d / |d|.
Vec3 corrected_face_gradient(const Vec3& g_average, double phi_left, double phi_right, const Vec3& d);
// The same with e and 1 / |d| given (cached per face by the residual, which calls this for four
// quantities on every face).
inline Vec3 corrected_face_gradient(const Vec3& g, double phi_left, double phi_right, const Vec3& e,
                                    double inverse_length) {
  const double correction = (phi_right - phi_left) * inverse_length - (g[0] * e[0] + g[1] * e[1] + g[2] * e[2]);
  return {g[0] + correction * e[0], g[1] + correction * e[1], g[2] + correction * e[2]};
}

// Viscous flux per unit area on a face with unit normal n; `velocity` the face velocity, mu, k the
// (total) viscosity and heat conductivity.
FlowVector viscous_flux(const Vec3& velocity, const VelocityTemperatureGradient& g, const Vec3& n, double mu, double k);

// Laminar viscosity of the gas at temperature T (Sutherland's law or the constant value).
double laminar_viscosity(const Gas& gas, double temperature);

}  // namespace wingrock::fullorder
