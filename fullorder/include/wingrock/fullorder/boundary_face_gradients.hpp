#pragma once
// Gradients at boundary faces that carry data (prescribed and far-field faces: the face state is known),
// by a quadratic least-squares fit anchored at the face's own value:
//   W(x) ~ W_f + g . (x - x_f) + 1/2 (x - x_f)^T H (x - x_f)
// fitted to the owner, the owner's least-squares stencil (LeastSquaresGradients::neighbours) and the other
// data-carrying boundary faces of those cells, weights 1 / |x - x_f|^2; g is the face gradient.
//
// Why: the viscous flux through such a face needs grad W at the face centroid. The owner's linear
// least-squares gradient is one-sided there (O(h) error from the curvature) and lives at the cell centre,
// O(h) away from the face centroid; the correction along centre-to-face (corrected_face_gradient) fixes
// only one direction. That O(h) face-flux error on the Dirichlet boundary of the tetrahedral
// Navier-Stokes MMS cost a third of an order (1.81 / 1.68 for rho / p, 16 -> 32). The quadratic fit is
// exact for quadratic fields on any cell shape, so the face gradient is O(h^2).
//
// Stored as data like the cell gradients: per face its points (cell or boundary face) with one weight
// vector each, grad W_f = sum_k weight_k (W_k - W_f). A face whose fit is rank deficient or badly
// conditioned (small stencils: the face-neighbour stencil of hexahedra) gets no operator (has() false)
// and the caller keeps its previous face gradient there.

#include <span>
#include <vector>

#include "wingrock/fullorder/gradients.hpp"
#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

class BoundaryFaceGradients {
 public:
  BoundaryFaceGradients() = default;
  // `fit`: one flag per boundary face (face order from num_interior_faces()): the faces that get an
  // operator; flagged faces are also the only boundary faces used as data points. `cells`: the cell
  // stencils to draw the points from.
  BoundaryFaceGradients(const Mesh& mesh, const LeastSquaresGradients& cells, const std::vector<bool>& fit);

  bool has(Index boundary_face) const {
    const auto b = static_cast<std::size_t>(boundary_face);
    return b + 1 < offsets_.size() && offsets_[b + 1] > offsets_[b];
  }
  // Gradient of every component of W at the centroid of boundary face `boundary_face` (0-based from
  // num_interior_faces(); has() must be true). w: one vector per cell; boundary_values: one per boundary
  // face (the face's own value is the anchor).
  FlowGradient compute(Index boundary_face, std::span<const FlowVector> w,
                       std::span<const FlowVector> boundary_values) const;

  // The operator as data (for tests and dumps): points >= 0 are cells, -1 - b boundary face b.
  std::span<const Index> points(Index boundary_face) const;
  std::span<const Vec3> weights(Index boundary_face) const;

 private:
  std::vector<Index> offsets_, points_;  // CSR per boundary face
  std::vector<Vec3> weights_;
};

// Value and gradient at the centroid of every interior face by the same weighted quadratic least-squares
// fit, centred at the face (the face value is an unknown of the fit too):
//   W(x) ~ W_f + g . (x - x_f) + 1/2 (x - x_f)^T H (x - x_f)
// over the owner, the neighbour, both cells' least-squares stencils and those cells' data-carrying
// boundary faces (`data_faces`, one flag per boundary face), weights 1 / |x - x_f|^2; plus a damping
// term along the normal on the fit's misfit at the two cells (Nishikawa's alpha damping, zero for
// quadratic fields, so the operator stays exact for them):
//   g_f = g + alpha / (n . d) [r_R - r_L] n,   r = W - W(x) (fit residual at the cell centre), d = x_R - x_L,
// which couples the two cells of the face directly (no odd-even decoupling of the viscous operator).
//
// Why: the viscous flux through an interior face needs grad W at the face centroid. The average of the
// two cell gradients plus the correction along the centre-to-centre line is the gradient at the midpoint
// of the two centres, and on triangle-based cells (tetrahedra, prisms) the face centroid is O(h) off that
// line: an O(h) face-flux error even with exact cell gradients. The fit is O(h^2) for the gradient and
// O(h^3) for the value at the face centroid. Measured (docs/verification/tet-ns-order.md): the face-flux
// error becomes second order, but the tetrahedral Navier-Stokes MMS order does not (1.71 / 1.76); the O(h)
// face errors cancel cell to cell, and what set the order were the O(h) cell gradients of the
// reconstruction (CellQuadraticGradients below).
//
// As data: per interior face its points (cells, or -1 - b for boundary face b) with a value weight and a
// gradient weight each, W_f = W_o + sum_k v_k (W_k - W_o), grad W_f = sum_k g_k (W_k - W_o) (o: owner).
// Faces whose fit has fewer than 10 points or a relative singular value < 1e-3 (e.g. the one-layer
// hexahedral face stencil without mirror images: all its points lie in one plane) get no operator
// (has() false).
class InteriorFaceGradients {
 public:
  InteriorFaceGradients() = default;
  // `mirror_faces` (one flag per boundary face, empty = none): symmetry planes; every stencil cell with
  // such a face adds its mirror image in it as a point (centre reflected, velocity reflected, density and
  // pressure the same: exact data for a solution symmetric about the plane), so that a fit next to the
  // plane is not one-sided across it (on a one-layer mesh the cells alone span only one cell thickness
  // normal to the planes).
  InteriorFaceGradients(const Mesh& mesh, const LeastSquaresGradients& cells, const std::vector<bool>& data_faces,
                        const std::vector<bool>& mirror_faces = {}, double damping = 4.0 / 3.0);

  bool has(Index face) const {
    const auto f = static_cast<std::size_t>(face);
    return f < usable_.size() && usable_[f] != 0;
  }
  // Value (`value`) and gradient (returned) of every component of W at the centroid of interior face
  // `face` (has() must be true); w, boundary_values as for BoundaryFaceGradients::compute; w must be
  // primitive (rho, u, v, w, p) when there are mirror points.
  FlowGradient compute(Index face, std::span<const FlowVector> w, std::span<const FlowVector> boundary_values,
                       FlowVector& value) const;

  std::span<const Index> points(Index face) const;
  std::span<const Vec3> weights(Index face) const;
  std::span<const double> value_weights(Index face) const;

 private:
  std::vector<Index> offsets_, points_;  // CSR per interior face
  std::vector<Vec3> weights_;
  std::vector<double> value_weights_;
  std::vector<Vec3> mirror_normal_;  // per point: the unit normal of its mirror plane, zero for no mirror
  std::vector<char> usable_;  // per interior face
};

// Cell gradients by the same quadratic least-squares fit, centred at the cell centre and anchored at the
// cell's value (9 unknowns): over the cell's least-squares stencil (LeastSquaresGradients::neighbours),
// the boundary faces of the cell and of its stencil cells (`data_faces`: their boundary values are data)
// and the mirror images in the symmetry faces (`mirror_faces`) of the cell and its stencil cells.
//
// Why: the linear least-squares gradient is only O(h) accurate on cells whose stencil is not symmetric
// about the centre (the vertex stencil of tetrahedra), and the MUSCL reconstruction with it left an O(h)
// part in the density and pressure of the tetrahedral Navier-Stokes MMS (orders 1.65 / 1.63; with these
// gradients 2.05 / 2.06: docs/verification/tet-ns-order.md). The fit's gradient is O(h^2). Cells without
// a usable fit (fewer than 9 points, relative singular value < 1e-3) get no operator (has() false) and
// keep the linear gradient. Meant for tetrahedra: on the one-layer hexahedral MMS (face stencil, only
// part of the cells get a fit) it is no better than the linear gradient (docs/verification/tet-ns-order.md).
class CellQuadraticGradients {
 public:
  CellQuadraticGradients() = default;
  CellQuadraticGradients(const Mesh& mesh, const LeastSquaresGradients& cells, const std::vector<bool>& data_faces,
                         const std::vector<bool>& mirror_faces);

  bool has(Index cell) const {
    const auto c = static_cast<std::size_t>(cell);
    return c + 1 < offsets_.size() && offsets_[c + 1] > offsets_[c];
  }
  // Overwrites out[c] for every cell with an operator (the others are left as they are); w primitive
  // (rho, u, v, w, p) per cell, boundary_values per boundary face. OpenMP over cells, no allocation.
  void compute(std::span<const FlowVector> w, std::span<const FlowVector> boundary_values, std::span<FlowGradient> out) const;

 private:
  std::vector<Index> offsets_, points_;  // CSR per cell: cells (>= 0) or -1 - b for boundary face b
  std::vector<Vec3> weights_, mirror_normal_;
};

}  // namespace wingrock::fullorder
