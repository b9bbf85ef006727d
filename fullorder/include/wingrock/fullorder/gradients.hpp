#pragma once
// Cell gradients by weighted least squares over the face neighbours (boundary faces contribute their
// face value at the face centroid), and the Venkatakrishnan limiter.
//
// The operator is stored as data — per interior face one weight vector for each side, per boundary face
// one for the owner — so that grad W_c = sum over faces of weight_{c,f} (W_other - W_c): exact for
// linear fields on any mesh (the least-squares normal matrix is inverted per cell once, at construction).
// Weights 1/|dx|^2 (inverse distance squared), the usual choice on stretched RANS meshes.

#include <span>
#include <vector>

#include "wingrock/fullorder/gas.hpp"
#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

using FlowGradient = std::array<Vec3, kFlowVariables>;  // d(variable)/d(x, y, z)

class LeastSquaresGradients {
 public:
  // Throws MeshError naming the cell if a cell's normal matrix is singular (too few independent
  // neighbours).
  explicit LeastSquaresGradients(const Mesh& mesh);

  // w: one primitive (or any) vector per cell; boundary_values: one per boundary face, in face order from
  // num_interior_faces(). out: one gradient per cell.
  void compute(const Mesh& mesh, std::span<const FlowVector> w, std::span<const FlowVector> boundary_values,
               std::span<FlowGradient> out) const;

  // Weights as data (for tests and dumps): owner and neighbour weight of face f.
  const Vec3& owner_weight(Index face) const { return owner_weight_[static_cast<std::size_t>(face)]; }
  const Vec3& neighbour_weight(Index face) const { return neighbour_weight_[static_cast<std::size_t>(face)]; }

 private:
  std::vector<Vec3> owner_weight_;      // all faces
  std::vector<Vec3> neighbour_weight_;  // interior faces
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
  // out: one limiter vector per cell.
  void compute(const Mesh& mesh, std::span<const FlowVector> w, std::span<const FlowVector> boundary_values,
               std::span<const FlowGradient> gradients, std::span<FlowVector> out) const;
};

}  // namespace wingrock::fullorder
