#include "wingrock/fullorder/flow_residual.hpp"

#include <cmath>
#include <stdexcept>

#include "wingrock/fullorder/block_sparse_matrix.hpp"
#include "wingrock/fullorder/viscous_flux.hpp"

namespace wingrock::fullorder {

std::string SpatialOptions::validate() const {
  if (order != 1 && order != 2) return "order must be 1 or 2";
  if (!(limiter_k >= 0.0)) return "limiter_k must be >= 0";
  bool known = false;
  for (const std::string& name : convective_flux_names()) known = known || name == flux;
  if (!known) return "unknown flux '" + flux + "'";
  known = false;
  for (const std::string& name : viscous_face_gradient_names()) known = known || name == viscous_face_gradient;
  if (!known) return "unknown viscous_face_gradient '" + viscous_face_gradient + "'";
  known = false;
  for (const std::string& name : cell_gradient_names()) known = known || name == cell_gradient;
  if (!known) return "unknown cell_gradient '" + cell_gradient + "'";
  return flux_options.validate();
}

const std::vector<std::string>& cell_gradient_names() {
  static const std::vector<std::string> names{"linear", "quadratic_fit"};
  return names;
}

const std::vector<std::string>& viscous_face_gradient_names() {
  static const std::vector<std::string> names{"average", "quadratic_fit"};
  return names;
}

namespace {

std::vector<bool> symmetry_faces(const Mesh& mesh, const std::vector<PatchBoundary>& boundaries) {
  std::vector<bool> use(static_cast<std::size_t>(mesh.num_faces() - mesh.num_interior_faces()), false);
  for (const PatchBoundary& b : boundaries) {
    if (b.kind != BoundaryKind::symmetry && b.kind != BoundaryKind::empty) continue;
    const auto& patches = mesh.patches();
    for (const BoundaryPatch& p : patches)
      if (p.name == b.patch)
        for (Index f = p.first_face; f < p.first_face + p.num_faces; ++f)
          use[static_cast<std::size_t>(f - mesh.num_interior_faces())] = true;
  }
  return use;
}

// Boundary faces whose face state is data (prescribed): their viscous face gradients come from a quadratic
// fit anchored at that state (boundary_face_gradients.hpp). Far-field faces keep the one-sided gradient
// until the fit is verified on the stretched far-field cells of the RANS cases.
std::vector<bool> data_faces(const Mesh& mesh, const std::vector<PatchBoundary>& boundaries) {
  std::vector<bool> use(static_cast<std::size_t>(mesh.num_faces() - mesh.num_interior_faces()), false);
  for (const PatchBoundary& b : boundaries) {
    if (b.kind != BoundaryKind::prescribed) continue;
    for (const BoundaryPatch& p : mesh.patches())
      if (p.name == b.patch)
        for (Index f = p.first_face; f < p.first_face + p.num_faces; ++f)
          use[static_cast<std::size_t>(f - mesh.num_interior_faces())] = true;
  }
  return use;
}

}  // namespace

FlowResidual::FlowResidual(const Mesh& mesh, const Gas& gas, const FlowVector& free_stream,
                           std::vector<PatchBoundary> boundaries, const SpatialOptions& options)
    : mesh_(mesh),
      gas_(gas),
      free_stream_(free_stream),
      options_(options),
      gradients_(mesh, options.gradient_stencil, {}, symmetry_faces(mesh, boundaries)),
      interior_gradients_(mesh, options.gradient_stencil, symmetry_faces(mesh, boundaries), symmetry_faces(mesh, boundaries)) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument("spatial options: " + problem);
  flux_ = make_convective_flux(options.flux, options.flux_options, gas.gamma);
  const auto& patches = mesh.patches();
  boundary_of_patch_.resize(patches.size());
  std::vector<bool> assigned(patches.size(), false);
  for (const PatchBoundary& b : boundaries) {
    std::size_t p = 0;
    try {
      p = mesh.patch_index(b.patch);
    } catch (const MeshError& e) {
      throw std::invalid_argument(std::string("boundary condition for ") + e.what());
    }
    if (assigned[p]) throw std::invalid_argument("patch '" + b.patch + "' has two boundary conditions");
    assigned[p] = true;
    boundary_of_patch_[p] = b;
  }
  for (std::size_t p = 0; p < patches.size(); ++p)
    if (!assigned[p]) throw std::invalid_argument("patch '" + patches[p].name + "' has no boundary condition");

  const Index nf = mesh.num_faces(), ni = mesh.num_interior_faces(), nc = mesh.num_cells();
  patch_of_face_.resize(static_cast<std::size_t>(nf - ni));
  for (std::size_t p = 0; p < patches.size(); ++p)
    for (Index f = patches[p].first_face; f < patches[p].first_face + patches[p].num_faces; ++f)
      patch_of_face_[static_cast<std::size_t>(f - ni)] = static_cast<int>(p);
  unit_normal_.resize(static_cast<std::size_t>(nf));
  face_area_.resize(static_cast<std::size_t>(nf));
  centre_direction_.resize(static_cast<std::size_t>(nf));
  inverse_centre_distance_.resize(static_cast<std::size_t>(nf));
  cache_face_geometry();
  vn_.assign(static_cast<std::size_t>(nf), 0.0);
  empty_face_.assign(static_cast<std::size_t>(nf - ni), 0);
  for (Index f = ni; f < nf; ++f)
    if (boundary_of_face(f).kind == BoundaryKind::empty) empty_face_[static_cast<std::size_t>(f - ni)] = 1;
  check_empty_faces();
  limiter_.k = options.limiter_k;
  limiter_.length = 1.0;
  const double speed = std::sqrt(free_stream[1] * free_stream[1] + free_stream[2] * free_stream[2] +
                                 free_stream[3] * free_stream[3]);
  const double c_inf = sound_speed(free_stream, gas.gamma);
  const double vref = std::max(speed, 0.1 * c_inf);
  limiter_.scale = {free_stream[0], vref, vref, vref, free_stream[4]};
  limiter_.set_geometry(mesh);
  build_fit_operators();
  w_.resize(static_cast<std::size_t>(nc));
  psi_.assign(static_cast<std::size_t>(nc), FlowVector{1, 1, 1, 1, 1});
  grad_.resize(static_cast<std::size_t>(nc));
  boundary_face_.resize(static_cast<std::size_t>(nf - ni));
  face_flux_.resize(static_cast<std::size_t>(nf));
}

// A 2-D mesh's empty planes: all their faces normal to one axis and every other face parallel to it (to
// 1e-9), and the free stream in the planes.
void FlowResidual::check_empty_faces() const {
  const Index ni = mesh_.num_interior_faces();
  const Vec3* axis = nullptr;
  auto along_axis = [&](const Vec3& v) { return v[0] * (*axis)[0] + v[1] * (*axis)[1] + v[2] * (*axis)[2]; };
  for (std::size_t b = 0; b < empty_face_.size(); ++b) {
    if (!empty_face_[b]) continue;
    const Index f = ni + static_cast<Index>(b);
    const Vec3& n = unit_normal_[static_cast<std::size_t>(f)];
    if (!axis) axis = &n;
    if (std::abs(std::abs(along_axis(n)) - 1.0) > 1e-9) {
      const Vec3& x = mesh_.face_centroids()[static_cast<std::size_t>(f)];
      throw std::invalid_argument("patch '" + boundary_of_face(f).patch + "' is empty (2-D) but its face at (" +
                                  std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) +
                                  ") is not parallel to the other empty faces: a 2-D mesh is one cell thick between two "
                                  "parallel planes");
    }
  }
  if (!axis) return;
  // An extrusion along the axis: every other face parallel to it (so the two planes' faces of a cell cancel).
  for (Index f = 0; f < mesh_.num_faces(); ++f) {
    if (f >= ni && empty_face_[static_cast<std::size_t>(f - ni)]) continue;
    const double component = along_axis(unit_normal_[static_cast<std::size_t>(f)]);
    if (std::abs(component) > 1e-9) {
      const Vec3& x = mesh_.face_centroids()[static_cast<std::size_t>(f)];
      throw std::invalid_argument("the mesh has empty (2-D) patches but is not an extrusion normal to them: the face at (" +
                                  std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) +
                                  ") has a normal component " + std::to_string(component) + " along theirs (expected 0)");
    }
  }
  const double speed = std::sqrt(free_stream_[1] * free_stream_[1] + free_stream_[2] * free_stream_[2] +
                                 free_stream_[3] * free_stream_[3]);
  const double normal = along_axis(Vec3{free_stream_[1], free_stream_[2], free_stream_[3]});
  if (std::abs(normal) > 1e-9 * std::max(speed, 1e-300))
    throw std::invalid_argument("empty (2-D) patches need a free stream in their plane, but it has velocity " +
                                std::to_string(normal) + " m/s along their normal");
}

double FlowResidual::face_eddy_viscosity(Index f) const {
  if (mu_t_.empty()) return 0.0;
  const Index ni = mesh_.num_interior_faces();
  const auto o = static_cast<std::size_t>(mesh_.face_owner(f));
  if (f < ni) return 0.5 * (mu_t_[o] + mu_t_[static_cast<std::size_t>(mesh_.face_neighbour(f))]);
  return boundary_of_face(f).kind == BoundaryKind::no_slip_wall ? 0.0 : mu_t_[o];
}

const FlowVector& FlowResidual::outside_state(std::size_t boundary_face) const {
  return farfield_outside_.empty() ? free_stream_ : farfield_outside_[boundary_face];
}

void FlowResidual::set_farfield_states(std::vector<FlowVector> outside) {
  if (!outside.empty() && outside.size() != boundary_face_.size())
    throw std::invalid_argument("set_farfield_states: one state per boundary face expected");
  farfield_outside_ = std::move(outside);
}

void FlowResidual::set_eddy_viscosity(std::span<const double> mu_t) {
  if (!mu_t.empty() && mu_t.size() != w_.size())
    throw std::invalid_argument("set_eddy_viscosity: one value per cell expected (" + std::to_string(w_.size()) + "), got " +
                                std::to_string(mu_t.size()));
  mu_t_.assign(mu_t.begin(), mu_t.end());
}

void FlowResidual::set_face_normal_speeds(std::vector<double> vn) {
  if (vn.size() != vn_.size()) throw std::invalid_argument("set_face_normal_speeds: one value per face expected");
  const Index ni = mesh_.num_interior_faces();
  for (std::size_t b = 0; b < empty_face_.size(); ++b)
    if (empty_face_[b] && vn[static_cast<std::size_t>(ni) + b] != 0.0)
      throw std::invalid_argument("set_face_normal_speeds: patch '" + boundary_of_face(ni + static_cast<Index>(b)).patch +
                                  "' is empty (2-D), so the mesh may only move in its plane, but a face moves at " +
                                  std::to_string(vn[static_cast<std::size_t>(ni) + b]) + " m/s along its normal");
  vn_ = std::move(vn);
}

void FlowResidual::set_boundary_face_velocities(std::vector<Vec3> velocities) {
  if (!velocities.empty() && velocities.size() != boundary_face_.size())
    throw std::invalid_argument("set_boundary_face_velocities: one velocity per boundary face expected (" +
                                std::to_string(boundary_face_.size()) + "), got " + std::to_string(velocities.size()));
  boundary_velocity_ = std::move(velocities);
}

void FlowResidual::cache_face_geometry() {
  for (Index f = 0; f < mesh_.num_faces(); ++f) {
    const Vec3& s = mesh_.face_area_vectors()[static_cast<std::size_t>(f)];
    const double a = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    face_area_[static_cast<std::size_t>(f)] = a;
    unit_normal_[static_cast<std::size_t>(f)] = {s[0] / a, s[1] / a, s[2] / a};
    // Owner centre to the neighbour's centre (interior) or to the face centroid (boundary).
    const Vec3& xo = mesh_.cell_centroids()[static_cast<std::size_t>(mesh_.face_owner(f))];
    const Vec3& xn = f < mesh_.num_interior_faces()
                         ? mesh_.cell_centroids()[static_cast<std::size_t>(mesh_.face_neighbour(f))]
                         : mesh_.face_centroids()[static_cast<std::size_t>(f)];
    const Vec3 d{xn[0] - xo[0], xn[1] - xo[1], xn[2] - xo[2]};
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    centre_direction_[static_cast<std::size_t>(f)] = {d[0] / length, d[1] / length, d[2] / length};
    inverse_centre_distance_[static_cast<std::size_t>(f)] = 1.0 / length;
  }
}

void FlowResidual::update_geometry() {
  cache_face_geometry();
  check_empty_faces();
  gradients_ = LeastSquaresGradients(mesh_, options_.gradient_stencil, {}, symmetry_faces(mesh_, boundary_of_patch_));
  interior_gradients_ = LeastSquaresGradients(mesh_, options_.gradient_stencil, symmetry_faces(mesh_, boundary_of_patch_),
                                              symmetry_faces(mesh_, boundary_of_patch_));
  limiter_.set_geometry(mesh_);
  build_fit_operators();
}

void FlowResidual::build_fit_operators() {
  if (options_.cell_gradient == "quadratic_fit") {
    const std::vector<bool> mirror = symmetry_faces(mesh_, boundary_of_patch_);
    std::vector<bool> data(mirror.size());
    for (std::size_t b = 0; b < mirror.size(); ++b) data[b] = !mirror[b];
    cell_quadratic_ = CellQuadraticGradients(mesh_, gradients_, data, mirror);
  }
  if (options_.model != FlowModel::navier_stokes) return;
  const std::vector<bool> data = data_faces(mesh_, boundary_of_patch_);
  face_gradients_ = BoundaryFaceGradients(mesh_, gradients_, data);
  if (options_.viscous_face_gradient == "quadratic_fit")
    interior_face_gradients_ = InteriorFaceGradients(mesh_, gradients_, data, symmetry_faces(mesh_, boundary_of_patch_));
}

namespace {

// `face_velocity`: the face's own velocity on a moving mesh (set_boundary_face_velocities), else null.
BoundaryState boundary_state(const PatchBoundary& b, const FlowVector& wi, const FlowVector& w_inf, const Vec3& n,
                             double vn, double gamma, const Vec3* face_velocity = nullptr) {
  switch (b.kind) {
    case BoundaryKind::farfield: return farfield_state(wi, w_inf, n, vn, gamma);
    case BoundaryKind::slip_wall: return slip_wall_state(wi, n, face_velocity ? *face_velocity : b.wall_velocity);
    case BoundaryKind::symmetry:
    case BoundaryKind::empty: return slip_wall_state(wi, n, face_velocity ? *face_velocity : Vec3{0.0, 0.0, 0.0});
    case BoundaryKind::no_slip_wall: return no_slip_wall_state(wi, face_velocity ? *face_velocity : b.wall_velocity);
    case BoundaryKind::prescribed: return {w_inf, w_inf};
    case BoundaryKind::overset: return {wi, wi};
  }
  return {wi, wi};
}

bool physical(const FlowVector& w) { return w[0] > 0.0 && w[4] > 0.0 && std::isfinite(w[0]) && std::isfinite(w[4]); }

}  // namespace

void FlowResidual::update_state(std::span<const FlowVector> conservative) {
  const Index nc = mesh_.num_cells(), nf = mesh_.num_faces(), ni = mesh_.num_interior_faces();
  const double gamma = gas_.gamma;
  for (Index c = 0; c < nc; ++c) {
    w_[static_cast<std::size_t>(c)] = primitive_from_conservative(conservative[static_cast<std::size_t>(c)], gamma);
    if (!physical(w_[static_cast<std::size_t>(c)])) {
      const Vec3& x = mesh_.cell_centroids()[static_cast<std::size_t>(c)];
      throw std::domain_error("non-physical state in cell " + std::to_string(c) + " at (" + std::to_string(x[0]) +
                              ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) + "): density " +
                              std::to_string(w_[static_cast<std::size_t>(c)][0]) + ", pressure " +
                              std::to_string(w_[static_cast<std::size_t>(c)][4]));
    }
  }
  for (Index f = ni; f < nf; ++f) {
    const auto b = static_cast<std::size_t>(f - ni);
    boundary_face_[b] = boundary_state(boundary_of_patch_[static_cast<std::size_t>(patch_of_face_[b])],
                                       w_[static_cast<std::size_t>(mesh_.face_owner(f))], outside_state(b),
                                       unit_normal_[static_cast<std::size_t>(f)], vn_[static_cast<std::size_t>(f)], gamma,
                                       face_velocity(b))
                            .face;
  }
  const bool second = options_.order == 2;
  const bool viscous = options_.model == FlowModel::navier_stokes;
  const auto centres = mesh_.cell_centroids();
  const auto face_centres = mesh_.face_centroids();
  if (second || viscous) {
    // Boundary face states from the cell-centre states are O(h) off, which would make the gradients of
    // boundary cells O(1) wrong; the face states come instead from the interior state extrapolated with
    // gradients of the interior stencil (plus symmetry planes, as mirror images of the cell).
    interior_gradients_.compute(mesh_, w_, boundary_face_, grad_);
    for (Index f = ni; f < nf; ++f) {
      const auto b = static_cast<std::size_t>(f - ni);
      const auto o = static_cast<std::size_t>(mesh_.face_owner(f));
      const Vec3& xf = face_centres[static_cast<std::size_t>(f)];
      FlowVector wf = w_[o];
      for (int k = 0; k < kFlowVariables; ++k)
        for (int d = 0; d < 3; ++d) wf[k] += grad_[o][k][d] * (xf[d] - centres[o][d]);
      if (!physical(wf)) continue;
      boundary_face_[b] = boundary_state(boundary_of_patch_[static_cast<std::size_t>(patch_of_face_[b])], wf, outside_state(b),
                                         unit_normal_[static_cast<std::size_t>(f)], vn_[static_cast<std::size_t>(f)], gamma,
                                         face_velocity(b))
                              .face;
    }
    gradients_.compute(mesh_, w_, boundary_face_, grad_);
    if (options_.cell_gradient == "quadratic_fit") cell_quadratic_.compute(w_, boundary_face_, grad_);
    if (second && options_.limiter) limiter_.compute(mesh_, w_, boundary_face_, grad_, psi_);
  }
}

void FlowResidual::evaluate(std::span<const FlowVector> conservative, std::span<FlowVector> residual) {
  update_state(conservative);
  const Index nc = mesh_.num_cells(), nf = mesh_.num_faces(), ni = mesh_.num_interior_faces();
  const double gamma = gas_.gamma;
  const bool second = options_.order == 2;
  const bool viscous = options_.model == FlowModel::navier_stokes;
  const auto centres = mesh_.cell_centroids();
  const auto face_centres = mesh_.face_centroids();
  const double gas_constant = gas_.gas_constant;
  const double cp = gamma * gas_constant / (gamma - 1.0);
  // grad T from grad rho and grad p: T = p / (rho R).
  auto temperature_gradient = [&](std::size_t c) {
    const FlowVector& w = w_[c];
    Vec3 g;
    for (int d = 0; d < 3; ++d) g[d] = (grad_[c][4][d] - w[4] / w[0] * grad_[c][0][d]) / (w[0] * gas_constant);
    return g;
  };
  // Viscous flux through face f (per unit area), from the face state and the corrected face gradients.
  auto viscous_face_flux = [&](Index f) {
    const auto fi = static_cast<std::size_t>(f);
    const auto o = static_cast<std::size_t>(mesh_.face_owner(f));
    const Vec3& n = unit_normal_[fi];
    VelocityTemperatureGradient g;
    Vec3 velocity;
    double temperature = 0.0;
    bool heat_flux = true;
    const Vec3 tl = temperature_gradient(o);
    const double t_left = w_[o][4] / (w_[o][0] * gas_constant);
    if (f < ni) {
      const auto nb = static_cast<std::size_t>(mesh_.face_neighbour(f));
      const Vec3 tr = temperature_gradient(nb);
      const double t_right = w_[nb][4] / (w_[nb][0] * gas_constant);
      const Vec3& e = centre_direction_[fi];
      const double inverse_length = inverse_centre_distance_[fi];
      for (int i = 0; i < 3; ++i) {
        const Vec3 avg{0.5 * (grad_[o][1 + i][0] + grad_[nb][1 + i][0]), 0.5 * (grad_[o][1 + i][1] + grad_[nb][1 + i][1]),
                       0.5 * (grad_[o][1 + i][2] + grad_[nb][1 + i][2])};
        g[static_cast<std::size_t>(i)] = corrected_face_gradient(avg, w_[o][1 + i], w_[nb][1 + i], e, inverse_length);
        velocity[static_cast<std::size_t>(i)] = 0.5 * (w_[o][1 + i] + w_[nb][1 + i]);
      }
      const Vec3 avg{0.5 * (tl[0] + tr[0]), 0.5 * (tl[1] + tr[1]), 0.5 * (tl[2] + tr[2])};
      g[3] = corrected_face_gradient(avg, t_left, t_right, e, inverse_length);
      temperature = 0.5 * (t_left + t_right);
      if (interior_face_gradients_.has(f)) {  // value and gradient at the face centroid, not at the centres' midpoint
        FlowVector wf;
        const FlowGradient gf = interior_face_gradients_.compute(f, w_, boundary_face_, wf);
        if (physical(wf)) {
          for (int i = 0; i < 3; ++i) {
            g[static_cast<std::size_t>(i)] = gf[static_cast<std::size_t>(1 + i)];
            velocity[static_cast<std::size_t>(i)] = wf[1 + i];
          }
          for (int d = 0; d < 3; ++d) g[3][d] = (gf[4][d] - wf[4] / wf[0] * gf[0][d]) / (wf[0] * gas_constant);
          temperature = wf[4] / (wf[0] * gas_constant);
        }
      }
    } else if (boundary_of_patch_[static_cast<std::size_t>(patch_of_face_[static_cast<std::size_t>(f - ni)])].kind ==
               BoundaryKind::symmetry) {
      // Symmetry plane: the face between the cell and its mirror image (centres 2 d_n apart along n, the
      // velocity and its gradient reflected), so the normal derivatives of the even quantities vanish at
      // the plane. From the face centroid instead, the one-sided difference along the oblique centre-to-face
      // vector leaves an O(h) shear stress on tetrahedra: an O(1) truncation error in every cell on the plane.
      const Vec3& xf = face_centres[fi];
      const double dn = (xf[0] - centres[o][0]) * n[0] + (xf[1] - centres[o][1]) * n[1] + (xf[2] - centres[o][2]) * n[2];
      const double qn = w_[o][1] * n[0] + w_[o][2] * n[1] + w_[o][3] * n[2];
      for (int i = 0; i < 3; ++i) {
        // Row i of (G + R G R) / 2 with R = I - 2 n n^T, then the normal difference (u_i - u_i^mirror) / (2 dn).
        const Vec3& gi = grad_[o][1 + i];
        Vec3 gn{};  // G^T n  (column sums along n)
        for (int j = 0; j < 3; ++j) gn[j] = grad_[o][1][j] * n[0] + grad_[o][2][j] * n[1] + grad_[o][3][j] * n[2];
        const double gi_n = gi[0] * n[0] + gi[1] * n[1] + gi[2] * n[2];
        const double n_g_n = gn[0] * n[0] + gn[1] * n[1] + gn[2] * n[2];
        Vec3 avg;
        for (int j = 0; j < 3; ++j)
          avg[j] = gi[j] - n[i] * gn[j] - gi_n * n[j] + 2.0 * n[i] * n_g_n * n[j];
        const double difference = -qn * n[i] / dn;  // (u_i^mirror - u_i) / (2 dn), u^mirror = u - 2 qn n
        const double along = avg[0] * n[0] + avg[1] * n[1] + avg[2] * n[2];
        for (int j = 0; j < 3; ++j) g[static_cast<std::size_t>(i)][j] = avg[j] + (difference - along) * n[j];
        velocity[static_cast<std::size_t>(i)] = w_[o][1 + i] - qn * n[i];
      }
      g[3] = {tl[0] - (tl[0] * n[0] + tl[1] * n[1] + tl[2] * n[2]) * n[0],
              tl[1] - (tl[0] * n[0] + tl[1] * n[1] + tl[2] * n[2]) * n[1],
              tl[2] - (tl[0] * n[0] + tl[1] * n[1] + tl[2] * n[2]) * n[2]};
      temperature = t_left;
      heat_flux = false;
    } else {
      const auto b = static_cast<std::size_t>(f - ni);
      const FlowVector& wf = boundary_face_[b];
      const Vec3& e = centre_direction_[fi];
      const double inverse_length = inverse_centre_distance_[fi];
      for (int i = 0; i < 3; ++i) {
        g[static_cast<std::size_t>(i)] = corrected_face_gradient(grad_[o][1 + i], w_[o][1 + i], wf[1 + i], e, inverse_length);
        velocity[static_cast<std::size_t>(i)] = wf[1 + i];
      }
      const double t_face = wf[4] / (wf[0] * gas_constant);
      g[3] = corrected_face_gradient(tl, t_left, t_face, e, inverse_length);
      temperature = t_face;
      const BoundaryKind kind = boundary_of_patch_[static_cast<std::size_t>(patch_of_face_[b])].kind;
      heat_flux = kind == BoundaryKind::farfield || kind == BoundaryKind::prescribed;
      if (face_gradients_.has(static_cast<Index>(b))) {  // O(h^2) at the face centroid, not O(h)
        const FlowGradient gf = face_gradients_.compute(static_cast<Index>(b), w_, boundary_face_);
        for (int i = 0; i < 3; ++i) g[static_cast<std::size_t>(i)] = gf[static_cast<std::size_t>(1 + i)];
        for (int d = 0; d < 3; ++d) g[3][d] = (gf[4][d] - wf[4] / wf[0] * gf[0][d]) / (wf[0] * gas_constant);
      }
    }
    const double mu = laminar_viscosity(gas_, temperature);
    const double mu_t = face_eddy_viscosity(f);
    return viscous_flux(velocity, g, n, mu + mu_t,
                        heat_flux ? cp * (mu / gas_.prandtl + mu_t / gas_.prandtl_turbulent) : 0.0);
  };
  auto reconstruct = [&](Index cell, Index face) {
    const auto c = static_cast<std::size_t>(cell);
    if (!second) return w_[c];
    const Vec3& xf = face_centres[static_cast<std::size_t>(face)];
    const Vec3 dx{xf[0] - centres[c][0], xf[1] - centres[c][1], xf[2] - centres[c][2]};
    FlowVector w = w_[c];
    for (int k = 0; k < kFlowVariables; ++k)
      w[k] += psi_[c][k] * (grad_[c][k][0] * dx[0] + grad_[c][k][1] * dx[1] + grad_[c][k][2] * dx[2]);
    return physical(w) ? w : w_[c];  // positivity: first order at this face
  };

#pragma omp parallel for schedule(static)
  for (Index f = 0; f < nf; ++f) {
    const auto fi = static_cast<std::size_t>(f);
    const Vec3& n = unit_normal_[fi];
    if (f >= ni && empty_face_[static_cast<std::size_t>(f - ni)]) {
      face_flux_[fi] = FlowVector{};
      continue;
    }
    const FlowVector wl = reconstruct(mesh_.face_owner(f), f);
    FlowVector wr;
    if (f < ni) {
      wr = reconstruct(mesh_.face_neighbour(f), f);
    } else {
      const auto b = static_cast<std::size_t>(f - ni);
      wr = boundary_state(boundary_of_patch_[static_cast<std::size_t>(patch_of_face_[b])], wl, outside_state(b), n, vn_[fi],
                          gamma, face_velocity(b))
               .ghost;
    }
    FlowVector flux = flux_->flux(wl, wr, n, vn_[fi]);
    if (viscous) {
      const FlowVector fv = viscous_face_flux(f);
      for (int k = 0; k < kFlowVariables; ++k) flux[k] -= fv[k];
    }
    for (double& v : flux) v *= face_area_[fi];
    face_flux_[fi] = flux;
  }

#pragma omp parallel for schedule(static)
  for (Index c = 0; c < nc; ++c) {
    FlowVector r{0, 0, 0, 0, 0};
    for (const Index f : mesh_.cell_faces(c)) {
      const double sign = mesh_.face_owner(f) == c ? 1.0 : -1.0;
      for (int v = 0; v < kFlowVariables; ++v) r[v] += sign * face_flux_[static_cast<std::size_t>(f)][v];
    }
    residual[static_cast<std::size_t>(c)] = r;
  }
}

void FlowResidual::spectral_radii(std::span<double> out) const {
  const Index nc = mesh_.num_cells(), nf = mesh_.num_faces(), ni = mesh_.num_interior_faces();
  for (Index c = 0; c < nc; ++c) out[static_cast<std::size_t>(c)] = 0.0;
  // Viscous spectral radius (Blazek eq. 6.21): max(4/3, gamma/Pr) mu / rho |S|^2 / V.
  auto viscous_radius = [&](const FlowVector& w, std::size_t face, std::size_t cell) {
    if (options_.model != FlowModel::navier_stokes) return 0.0;
    const double mu = laminar_viscosity(gas_, w[4] / (w[0] * gas_.gas_constant));
    const double mu_t = face_eddy_viscosity(static_cast<Index>(face));
    return std::max(4.0 / 3.0 * (mu + mu_t), gas_.gamma * (mu / gas_.prandtl + mu_t / gas_.prandtl_turbulent)) / w[0] *
           face_area_[face] * face_area_[face] / mesh_.cell_volumes()[cell];
  };
  for (Index f = 0; f < nf; ++f) {
    const auto fi = static_cast<std::size_t>(f);
    const Vec3& n = unit_normal_[fi];
    auto radius = [&](const FlowVector& w) {
      return std::abs(w[1] * n[0] + w[2] * n[1] + w[3] * n[2] - vn_[fi]) + sound_speed(w, gas_.gamma);
    };
    const Index o = mesh_.face_owner(f);
    if (f < ni) {
      const Index nb = mesh_.face_neighbour(f);
      FlowVector avg;
      for (int k = 0; k < kFlowVariables; ++k)
        avg[k] = 0.5 * (w_[static_cast<std::size_t>(o)][k] + w_[static_cast<std::size_t>(nb)][k]);
      const double r = radius(avg) * face_area_[fi];
      out[static_cast<std::size_t>(o)] += r + viscous_radius(avg, fi, static_cast<std::size_t>(o));
      out[static_cast<std::size_t>(nb)] += r + viscous_radius(avg, fi, static_cast<std::size_t>(nb));
    } else if (!empty_face_[static_cast<std::size_t>(f - ni)]) {
      const FlowVector& w = w_[static_cast<std::size_t>(o)];
      out[static_cast<std::size_t>(o)] += radius(w) * face_area_[fi] + viscous_radius(w, fi, static_cast<std::size_t>(o));
    }
  }
}

// Forward differences of the first-order numerical flux (the scheme's own flux and boundary conditions,
// so the dissipation of the operator matches the residual's; cheaper to keep right than an analytic Roe
// Jacobian), step 1e-7 of the free-stream magnitude of each conservative variable.
void FlowResidual::add_jacobian(BlockSparseMatrix& jacobian) const {
  const Index ni = mesh_.num_interior_faces();
  const double gamma = gas_.gamma;
  constexpr int kB = kFlowVariables;
  const FlowVector u_inf = conservative_from_primitive(free_stream_, gamma);
  const double speed_inf = std::sqrt(free_stream_[1] * free_stream_[1] + free_stream_[2] * free_stream_[2] +
                                     free_stream_[3] * free_stream_[3]);
  const double momentum_scale = free_stream_[0] * std::max(speed_inf, sound_speed(free_stream_, gamma));
  const FlowVector scale{u_inf[0], momentum_scale, momentum_scale, momentum_scale, u_inf[4]};

  auto face_flux = [&](Index f, const FlowVector& wl, const FlowVector* wr) {
    const auto fi = static_cast<std::size_t>(f);
    if (wr) return flux_->flux(wl, *wr, unit_normal_[fi], vn_[fi]);
    const auto b = static_cast<std::size_t>(f - ni);
    const FlowVector ghost = boundary_state(boundary_of_patch_[static_cast<std::size_t>(patch_of_face_[b])], wl, outside_state(b),
                                            unit_normal_[fi], vn_[fi], gamma, face_velocity(b))
                                 .ghost;
    return flux_->flux(wl, ghost, unit_normal_[fi], vn_[fi]);
  };
  // Column k of dF/dU_side by a forward difference in the conservative variable k of that side.
  auto derivative = [&](Index f, const FlowVector& wl, const FlowVector* wr, bool perturb_left, const FlowVector& f0) {
    FlowBlock d{};
    const FlowVector& w = perturb_left ? wl : *wr;
    const FlowVector u = conservative_from_primitive(w, gamma);
    for (int k = 0; k < kB; ++k) {
      FlowVector up = u;
      const double h = 1e-7 * std::max(std::abs(u[k]), scale[k]);
      up[k] += h;
      const FlowVector wp = primitive_from_conservative(up, gamma);
      const FlowVector fp = perturb_left ? face_flux(f, wp, wr) : face_flux(f, wl, &wp);
      for (int r = 0; r < kB; ++r) d[static_cast<std::size_t>(r * kB + k)] = (fp[r] - f0[r]) / h;
    }
    return d;
  };

  // Face kernels in parallel (owner computes; the matrix is bit-identical to the serial face loop).
  using S = FaceBlockList::Side;
  assemble_faces_parallel(jacobian, mesh_, [&](Index f, FaceBlockList& out) {
    const double area = face_area_[static_cast<std::size_t>(f)];
    const Index o = mesh_.face_owner(f);
    const FlowVector& wl = w_[static_cast<std::size_t>(o)];
    if (f < ni) {
      const Index nb = mesh_.face_neighbour(f);
      const FlowVector& wr = w_[static_cast<std::size_t>(nb)];
      const FlowVector f0 = face_flux(f, wl, &wr);
      const FlowBlock al = derivative(f, wl, &wr, true, f0);
      const FlowBlock ar = derivative(f, wl, &wr, false, f0);
      out.add(S::owner, S::owner, al, area);
      out.add(S::owner, S::neighbour, ar, area);
      out.add(S::neighbour, S::owner, al, -area);
      out.add(S::neighbour, S::neighbour, ar, -area);
      if (options_.model == FlowModel::navier_stokes) {
        // Thin-layer approximation of the viscous Jacobian: d(F_v)/dU ~ -(mu |S| / (rho |d|)) diag(0, 1, 1, 1,
        // gamma / Pr) between the two cells (momentum through u = m / rho, energy through T).
        const Vec3& xo = mesh_.cell_centroids()[static_cast<std::size_t>(o)];
        const Vec3& xn = mesh_.cell_centroids()[static_cast<std::size_t>(nb)];
        const double dist = std::sqrt((xn[0] - xo[0]) * (xn[0] - xo[0]) + (xn[1] - xo[1]) * (xn[1] - xo[1]) +
                                      (xn[2] - xo[2]) * (xn[2] - xo[2]));
        FlowBlock dv{};
        const double rho = 0.5 * (wl[0] + wr[0]);
        const double mu = laminar_viscosity(gas_, 0.5 * (wl[4] / wl[0] + wr[4] / wr[0]) / gas_.gas_constant);
        const double mu_t = face_eddy_viscosity(f);
        const double a = (mu + mu_t) / (rho * dist);
        for (int k = 1; k <= 3; ++k) dv[static_cast<std::size_t>(k * kB + k)] = a;
        dv[static_cast<std::size_t>(4 * kB + 4)] = gamma * (mu / gas_.prandtl + mu_t / gas_.prandtl_turbulent) / (rho * dist);
        out.add(S::owner, S::owner, dv, area);
        out.add(S::owner, S::neighbour, dv, -area);
        out.add(S::neighbour, S::owner, dv, -area);
        out.add(S::neighbour, S::neighbour, dv, area);
      }
    } else if (!empty_face_[static_cast<std::size_t>(f - ni)]) {
      const FlowVector f0 = face_flux(f, wl, nullptr);
      out.add(S::owner, S::owner, derivative(f, wl, nullptr, true, f0), area);
      const auto b = static_cast<std::size_t>(f - ni);
      if (options_.model == FlowModel::navier_stokes &&
          boundary_of_patch_[static_cast<std::size_t>(patch_of_face_[b])].kind == BoundaryKind::no_slip_wall) {
        // Wall shear: the thin-layer term with the wall distance of the cell centre.
        const Vec3& xo = mesh_.cell_centroids()[static_cast<std::size_t>(o)];
        const Vec3& xf = mesh_.face_centroids()[static_cast<std::size_t>(f)];
        const Vec3& n = unit_normal_[static_cast<std::size_t>(f)];
        const double dist = std::abs((xf[0] - xo[0]) * n[0] + (xf[1] - xo[1]) * n[1] + (xf[2] - xo[2]) * n[2]);
        FlowBlock dv{};
        const double a = laminar_viscosity(gas_, wl[4] / (wl[0] * gas_.gas_constant)) / (wl[0] * dist);
        for (int k = 1; k <= 3; ++k) dv[static_cast<std::size_t>(k * kB + k)] = a;
        out.add(S::owner, S::owner, dv, area);
      }
    }
  });
}

}  // namespace wingrock::fullorder
