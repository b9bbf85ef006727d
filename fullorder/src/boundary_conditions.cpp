#include "wingrock/fullorder/boundary_conditions.hpp"

#include <cmath>

namespace wingrock::fullorder {

std::string_view to_string(BoundaryKind kind) {
  switch (kind) {
    case BoundaryKind::farfield: return "farfield";
    case BoundaryKind::slip_wall: return "slip_wall";
    case BoundaryKind::no_slip_wall: return "no_slip_wall";
    case BoundaryKind::symmetry: return "symmetry";
    case BoundaryKind::prescribed: return "prescribed";
    case BoundaryKind::overset: return "overset";
    case BoundaryKind::empty: return "empty";
  }
  return "?";
}

std::optional<BoundaryKind> parse_boundary_kind(std::string_view name) {
  for (BoundaryKind k : {BoundaryKind::farfield, BoundaryKind::slip_wall, BoundaryKind::no_slip_wall,
                         BoundaryKind::symmetry, BoundaryKind::prescribed, BoundaryKind::overset, BoundaryKind::empty})
    if (to_string(k) == name) return k;
  return std::nullopt;
}

// Riemann invariants R- = q - 2c/(gamma-1) (incoming from outside for subsonic flow), R+ = q + 2c/(gamma-1)
// from inside, with q the normal velocity relative to the face (Blazek sec. 8.4, Whitfield-Janus).
BoundaryState farfield_state(const FlowVector& wi, const FlowVector& w_inf, const Vec3& n, double vn_grid,
                             double gamma) {
  const double ci = sound_speed(wi, gamma), co = sound_speed(w_inf, gamma);
  const double qi = wi[1] * n[0] + wi[2] * n[1] + wi[3] * n[2] - vn_grid;
  const double qo = w_inf[1] * n[0] + w_inf[2] * n[1] + w_inf[3] * n[2] - vn_grid;
  BoundaryState s;
  if (qo <= -co) {  // supersonic inflow
    s.face = w_inf;
    s.ghost = w_inf;
    return s;
  }
  if (qi >= ci) {  // supersonic outflow
    s.face = wi;
    s.ghost = wi;
    return s;
  }
  const double r_plus = qi + 2.0 * ci / (gamma - 1.0);
  const double r_minus = qo - 2.0 * co / (gamma - 1.0);
  const double q = 0.5 * (r_plus + r_minus);
  const double c = 0.25 * (gamma - 1.0) * (r_plus - r_minus);
  const FlowVector& up = q < 0.0 ? w_inf : wi;  // inflow: entropy and tangential velocity from outside
  const double qu = up[1] * n[0] + up[2] * n[1] + up[3] * n[2] - vn_grid;
  const double entropy = up[4] / std::pow(up[0], gamma);
  const double rho = std::pow(c * c / (gamma * entropy), 1.0 / (gamma - 1.0));
  s.face = {rho, up[1] + (q - qu) * n[0], up[2] + (q - qu) * n[1], up[3] + (q - qu) * n[2], rho * c * c / gamma};
  s.ghost = s.face;
  return s;
}

BoundaryState slip_wall_state(const FlowVector& wi, const Vec3& n, const Vec3& wall_velocity) {
  const double qn = (wi[1] - wall_velocity[0]) * n[0] + (wi[2] - wall_velocity[1]) * n[1] +
                    (wi[3] - wall_velocity[2]) * n[2];
  BoundaryState s;
  s.ghost = {wi[0], wi[1] - 2.0 * qn * n[0], wi[2] - 2.0 * qn * n[1], wi[3] - 2.0 * qn * n[2], wi[4]};
  s.face = {wi[0], wi[1] - qn * n[0], wi[2] - qn * n[1], wi[3] - qn * n[2], wi[4]};
  return s;
}

BoundaryState no_slip_wall_state(const FlowVector& wi, const Vec3& wall_velocity) {
  BoundaryState s;
  s.ghost = {wi[0], 2.0 * wall_velocity[0] - wi[1], 2.0 * wall_velocity[1] - wi[2], 2.0 * wall_velocity[2] - wi[3],
             wi[4]};
  s.face = {wi[0], wall_velocity[0], wall_velocity[1], wall_velocity[2], wi[4]};
  return s;
}

}  // namespace wingrock::fullorder
