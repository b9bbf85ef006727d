#pragma once
// Cell gradients by weighted least squares over a stencil of neighbour cells — the face neighbours, or
// every cell sharing a node ("vertex" stencil, the robust choice on tetrahedra, whose four face
// neighbours make poor gradients) — plus the cell's own boundary faces at their centroids.
//
// The operator is stored as data — per cell its neighbours with one weight vector each, per boundary face
// one weight vector for its owner — so that grad W_c = sum_j weight_{c,j} (W_j - W_c): exact for linear
// fields on any mesh (the least-squares normal matrix is inverted per cell once, at construction).
// Weights 1/|dx|^2 (inverse distance squared), the usual choice on stretched RANS meshes.

#include <span>
#include <string_view>
#include <vector>

#include "wingrock/fullorder/gas.hpp"
#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

using FlowGradient = std::array<Vec3, kFlowVariables>;  // d(variable)/d(x, y, z)

enum class GradientStencil { face, vertex };

class LeastSquaresGradients {
 public:
  // `use_boundary_face`: one flag per boundary face (face order from num_interior_faces()), empty = all;
  // a cell whose stencil without its unflagged boundary faces is rank deficient falls back to all of
  // them. Throws MeshError naming the cell if a normal matrix is singular even then.
  //
  //
  // `mirror`: one flag per boundary face, empty = none; for symmetry planes, with primitive variables
  // (rho, u, v, w, p). A flagged face's data is the owner's mirror image in the face plane — the centre
  // reflected, the same density and pressure, the velocity reflected — which is exact data for a solution
  // symmetric about the plane (the ghost cell of a mirrored mesh); its boundary value is not used. A face
  // state at the face centroid would need an extrapolation first, and the cell-centre state there is O(h)
  // off wherever the centroid is not straight across from the cell centre (tetrahedra, prisms), making the
  // gradient O(1) wrong.
  explicit LeastSquaresGradients(const Mesh& mesh, GradientStencil stencil = GradientStencil::face,
                                 const std::vector<bool>& use_boundary_face = {}, const std::vector<bool>& mirror = {});

  // w: one primitive (or any) vector per cell; boundary_values: one per boundary face, in face order from
  // num_interior_faces(). out: one gradient per cell. OpenMP over cells.
  void compute(const Mesh& mesh, std::span<const FlowVector> w, std::span<const FlowVector> boundary_values,
               std::span<FlowGradient> out) const;

  // The stencil as data (for tests and dumps).
  std::span<const Index> neighbours(Index cell) const;
  std::span<const Vec3> weights(Index cell) const;
  const Vec3& boundary_weight(Index boundary_face) const { return boundary_weight_[static_cast<std::size_t>(boundary_face)]; }

 private:
  std::vector<Index> offsets_, neighbours_;
  std::vector<Vec3> weights_;
  std::vector<Vec3> boundary_weight_;     // per boundary face (zero when unused)
  std::vector<Vec3> mirror_normal_;       // per boundary face: unit normal of a mirror face, else zero
  std::vector<Index> cell_boundary_offsets_, cell_boundary_faces_;  // boundary faces (0-based) of each cell
};

// Venkatakrishnan's limiter (1995) per cell and variable: psi in [0, 1] such that the reconstruction
// W_c + psi grad W . (x_f - x_c) stays within the neighbours' range, smoothly, with eps^2 = (K h)^3
// (h = cell volume^(1/3), in units of `length`) times scale_v^2 letting smooth extrema through; the
// per-variable scale (e.g. free-stream density, speed, pressure) makes the threshold independent of the
// variables' units. K = 0 is the strict limiter; K of a few (default 5) the usual setting.
struct VenkatakrishnanLimiter {
  double k = 5.0;
  double length = 1.0;                      // reference length, m
  FlowVector scale{1.0, 1.0, 1.0, 1.0, 1.0};  // per-variable reference magnitudes

  // Caches what depends on the geometry only (cell -> face lists, (K h)^3 per cell); call after k and
  // length are set and again whenever the mesh moves. compute() without it (or with a stale cell count)
  // throws std::logic_error.
  void set_geometry(const Mesh& mesh);
  // out: one limiter vector per cell. Cells are independent (OpenMP over cells).
  void compute(const Mesh& mesh, std::span<const FlowVector> w, std::span<const FlowVector> boundary_values,
               std::span<const FlowGradient> gradients, std::span<FlowVector> out) const;

 private:
  std::vector<double> eps2_unit_;  // (K h / length)^3 per cell
};

}  // namespace wingrock::fullorder
