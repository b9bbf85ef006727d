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

}  // namespace wingrock::fullorder
