#pragma once
// Internals of the overset assembly: the closed wall surface used for explicit hole
// cutting (point-in-solid by ray parity), and the linear least-squares interpolation weights.

#include <array>
#include <span>
#include <vector>

#include "vec3_ops.hpp"
#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder::overset {

using vec3::add;
using vec3::cross;
using vec3::dot;
using vec3::sub;

// The wall faces of one component as triangles (fans of its faces), with a 2-D bin grid in the plane
// normal to a fixed, slightly skewed ray direction (so rays seldom graze edges of axis-aligned grids).
// inside(p): the parity of the crossings of the ray from p; correct for a closed (watertight) surface.
class WallSurface {
 public:
  WallSurface() = default;
  WallSurface(const Mesh& mesh, std::span<const Index> faces);
  bool empty() const { return triangles_.empty(); }
  bool inside(const Vec3& p) const;

 private:
  std::vector<std::array<Vec3, 3>> triangles_;
  Vec3 lower_{}, upper_{};  // bounding box of the surface
  Vec3 direction_{}, e1_{}, e2_{};
  double u0_ = 0.0, v0_ = 0.0, du_ = 1.0, dv_ = 1.0;
  int nu_ = 0, nv_ = 0;
  std::vector<int> bin_offsets_, bin_triangles_;  // CSR
};

// Weights w_j of the linear least-squares fit u(x) ~ a + g . (x - x_0) through the cells `points`
// (centroids from `centroids`, x_0 the first), evaluated at `target`: u(target) ~ sum_j w_j u_j, exact for
// linear fields. Empty when the fit is not determined (fewer than 4 points or nearly coplanar).
std::vector<double> linear_least_squares_weights(std::span<const Vec3> centroids, std::span<const Index> points,
                                                 const Vec3& target);

// The same for the full quadratic u(x) ~ a + g . d + d^T H d / 2 (10 coefficients): exact for quadratic
// fields (third-order interpolation). Empty when fewer than 10 points or the fit is not determined
// (e.g. points on two planes).
std::vector<double> quadratic_least_squares_weights(std::span<const Vec3> centroids, std::span<const Index> points,
                                                    const Vec3& target);

}  // namespace wingrock::fullorder::overset
