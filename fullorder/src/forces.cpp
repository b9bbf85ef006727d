#include "wingrock/fullorder/forces.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "wall_loads.hpp"
#include "wingrock/fullorder/viscous_flux.hpp"
#include "vec3_ops.hpp"

namespace wingrock::fullorder {

namespace {

using vec3::cross;
using vec3::dot;

void add(Vec3& to, const Vec3& v, double scale = 1.0) {
  for (int d = 0; d < 3; ++d) to[d] += scale * v[d];
}

}  // namespace

std::string ForceReference::validate() const {
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!finite_positive(area)) return "reference area must be > 0 (m^2), got " + std::to_string(area);
  if (!finite_positive(span)) return "reference span must be > 0 (m), got " + std::to_string(span);
  if (!finite_positive(chord)) return "reference chord must be > 0 (m), got " + std::to_string(chord);
  for (double x : moment_center)
    if (!std::isfinite(x)) return "reference moment_center must be finite";
  if (!std::isfinite(alpha) || std::abs(alpha) > std::numbers::pi) return "reference alpha must be in [-pi, pi] rad";
  if (!std::isfinite(beta) || std::abs(beta) > 0.5 * std::numbers::pi) return "reference beta must be in [-pi/2, pi/2] rad";
  if (!std::isfinite(dynamic_pressure) || dynamic_pressure < 0.0)
    return "reference dynamic_pressure must be >= 0 (Pa; 0 = from the free stream)";
  return {};
}

Vec3 free_stream_direction(double alpha, double beta) {
  return {std::cos(alpha) * std::cos(beta), -std::sin(beta), std::sin(alpha) * std::cos(beta)};
}

FlowAngles flow_angles(const Vec3& v) {
  const double speed = std::sqrt(dot(v, v));
  if (!(speed > 0.0)) return {};
  return {std::atan2(v[2], v[0]), std::asin(std::clamp(-v[1] / speed, -1.0, 1.0))};
}

double reference_dynamic_pressure(const FlowResidual& flow, const ForceReference& ref) {
  if (ref.dynamic_pressure > 0.0) return ref.dynamic_pressure;
  const FlowVector& w = flow.free_stream();
  return 0.5 * w[0] * (w[1] * w[1] + w[2] * w[2] + w[3] * w[3]);
}

Vec3 transfer_moment(const Vec3& moment, const Vec3& force, const Vec3& from, const Vec3& to) {
  const Vec3 r{from[0] - to[0], from[1] - to[1], from[2] - to[2]};
  Vec3 m = moment;
  add(m, cross(r, force));
  return m;
}

WallShear wall_shear_stress(const Vec3& u_cell, const Vec3& u_face, const Vec3& area_vector, const Vec3& x_cell,
                            const Vec3& x_face, double mu) {
  const double area = std::sqrt(dot(area_vector, area_vector));
  const Vec3 n{area_vector[0] / area, area_vector[1] / area, area_vector[2] / area};
  const Vec3 d{x_face[0] - x_cell[0], x_face[1] - x_cell[1], x_face[2] - x_cell[2]};
  double dn = dot(d, n);
  if (!(dn > 0.0)) dn = std::sqrt(dot(d, d));
  Vec3 du{u_cell[0] - u_face[0], u_cell[1] - u_face[1], u_cell[2] - u_face[2]};
  add(du, n, -dot(du, n));
  WallShear out;
  out.wall_distance = dn;
  for (int k = 0; k < 3; ++k) out.tau[k] = mu * du[k] / dn;
  return out;
}

std::vector<WallFaceLoad> wall_loads(const FlowResidual& flow, std::span<const std::size_t> wall_patches,
                                     std::span<const double> eddy_viscosity) {
  const Mesh& mesh = flow.mesh();
  if (!eddy_viscosity.empty() && eddy_viscosity.size() != static_cast<std::size_t>(mesh.num_cells()))
    throw std::invalid_argument("wall loads: eddy_viscosity has " + std::to_string(eddy_viscosity.size()) +
                                " values, expected one per cell (" + std::to_string(mesh.num_cells()) + ")");
  const auto states = flow.boundary_face_states();
  const auto cells = flow.primitive();
  const Index ni = mesh.num_interior_faces();
  const double p_inf = flow.free_stream()[4];
  const double gas_constant = flow.gas().gas_constant;
  std::vector<WallFaceLoad> loads;
  for (std::size_t p : wall_patches) {
    if (p >= mesh.patches().size())
      throw std::invalid_argument("wall loads: patch index " + std::to_string(p) + " out of range (the mesh has " +
                                  std::to_string(mesh.patches().size()) + " patches)");
    const BoundaryPatch& patch = mesh.patches()[p];
    const bool shear = flow.boundary_of_patch()[p].kind == BoundaryKind::no_slip_wall;
    for (Index f = patch.first_face; f < patch.first_face + patch.num_faces; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      const auto o = static_cast<std::size_t>(mesh.face_owner(f));
      const FlowVector& wf = states[static_cast<std::size_t>(f - ni)];
      const Vec3& s = mesh.face_area_vectors()[fi];
      WallFaceLoad load;
      load.patch = p;
      load.face = f;
      load.p_face = wf[4];
      load.rho_face = wf[0];
      for (int d = 0; d < 3; ++d) load.pressure_force[d] = (wf[4] - p_inf) * s[d];
      load.mu_laminar = laminar_viscosity(flow.gas(), wf[4] / (wf[0] * gas_constant));
      // mu_t vanishes on the wall (f_v1 ~ chi^3 -> 0), as in FlowResidual's wall flux: the laminar value.
      const double mu = load.mu_laminar;
      const FlowVector& wc = cells[o];
      const WallShear ws = wall_shear_stress({wc[1], wc[2], wc[3]}, {wf[1], wf[2], wf[3]}, s,
                                             mesh.cell_centroids()[o], mesh.face_centroids()[fi], mu);
      load.wall_distance = ws.wall_distance;
      if (shear) load.shear = ws.tau;
      loads.push_back(load);
    }
  }
  return loads;
}

ForceReport integrate_forces(const FlowResidual& flow, std::span<const std::size_t> wall_patches,
                             const ForceReference& ref, std::span<const double> eddy_viscosity) {
  if (const std::string error = ref.validate(); !error.empty()) throw std::invalid_argument("forces: " + error);
  const double q = reference_dynamic_pressure(flow, ref);
  if (!(q > 0.0))
    throw std::invalid_argument(
        "forces: the dynamic pressure is zero (free stream at rest); set ForceReference::dynamic_pressure");
  const Mesh& mesh = flow.mesh();
  ForceReport r;
  r.q = q;
  for (const WallFaceLoad& load : wall_loads(flow, wall_patches, eddy_viscosity)) {
    const auto fi = static_cast<std::size_t>(load.face);
    const Vec3& xf = mesh.face_centroids()[fi];
    const Vec3 arm{xf[0] - ref.moment_center[0], xf[1] - ref.moment_center[1], xf[2] - ref.moment_center[2]};
    const double area = std::sqrt(dot(mesh.face_area_vectors()[fi], mesh.face_area_vectors()[fi]));
    const Vec3 viscous{load.shear[0] * area, load.shear[1] * area, load.shear[2] * area};
    add(r.pressure_force, load.pressure_force);
    add(r.viscous_force, viscous);
    add(r.pressure_moment, cross(arm, load.pressure_force));
    add(r.viscous_moment, cross(arm, viscous));
  }
  for (int d = 0; d < 3; ++d) {
    r.force[d] = r.pressure_force[d] + r.viscous_force[d];
    r.moment[d] = r.pressure_moment[d] + r.viscous_moment[d];
  }
  r.force_body = mesh_to_body(r.force);
  r.moment_body = mesh_to_body(r.moment);
  const Vec3 e_drag = free_stream_direction(ref.alpha, ref.beta);
  const Vec3 e_lift{-std::sin(ref.alpha), 0.0, std::cos(ref.alpha)};
  const Vec3 e_side = cross(e_lift, e_drag);
  r.drag = dot(r.force, e_drag);
  r.lift = dot(r.force, e_lift);
  r.side_force = dot(r.force, e_side);
  const double qs = q * ref.area;
  r.CD = r.drag / qs;
  r.CL = r.lift / qs;
  r.CY = r.side_force / qs;
  r.CX = r.force_body[0] / qs;
  r.CYb = r.force_body[1] / qs;
  r.CZ = r.force_body[2] / qs;
  r.Cl = r.moment_body[0] / (qs * ref.span);
  r.Cm = r.moment_body[1] / (qs * ref.chord);
  r.Cn = r.moment_body[2] / (qs * ref.span);
  return r;
}

}  // namespace wingrock::fullorder
