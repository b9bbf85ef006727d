#include "wingrock/fullorder/viscous_flux.hpp"

#include <cmath>

namespace wingrock::fullorder {

Vec3 corrected_face_gradient(const Vec3& g, double phi_left, double phi_right, const Vec3& d) {
  const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  return corrected_face_gradient(g, phi_left, phi_right, Vec3{d[0] / length, d[1] / length, d[2] / length}, 1.0 / length);
}

FlowVector viscous_flux(const Vec3& velocity, const VelocityTemperatureGradient& g, const Vec3& n, double mu,
                        double k) {
  const double divergence = g[0][0] + g[1][1] + g[2][2];
  double tau[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) tau[i][j] = mu * (g[i][j] + g[j][i]) - (i == j ? 2.0 / 3.0 * mu * divergence : 0.0);
  FlowVector f{0.0, 0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < 3; ++i) {
    const double tn = tau[i][0] * n[0] + tau[i][1] * n[1] + tau[i][2] * n[2];
    f[1 + i] = tn;
    f[4] += velocity[i] * tn;
  }
  f[4] += k * (g[3][0] * n[0] + g[3][1] * n[1] + g[3][2] * n[2]);
  return f;
}

double laminar_viscosity(const Gas& gas, double temperature) {
  return gas.constant_viscosity > 0.0 ? gas.constant_viscosity : sutherland_viscosity(gas, temperature);
}

}  // namespace wingrock::fullorder
