#pragma once
// Structured blocks as unstructured meshes: an (ni x nj x nk)-cell block mapped from the unit cube by a
// user function, stored as hexahedra or split into prisms, tetrahedra or pyramids (for verification on
// every cell type). The six sides become patches named by BlockMeshSpec::patch_names (order imin, imax,
// jmin, jmax, kmin, kmax). Every split is conforming: neighbouring hexahedra split their shared faces
// the same way (Freudenthal/Kuhn tetrahedra along the (i,j,k) -> (i+1,j+1,k+1) diagonal; prisms split
// the k-faces along their (i,j) -> (i+1,j+1) diagonal; pyramids join each hexahedron face to a new
// centre node).

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

enum class BlockCellShape { hexa, prism, tetra, pyramid };

struct BlockMeshSpec {
  int ni = 1, nj = 1, nk = 1;  // cells per direction (>= 1)
  // Maps (xi, eta, zeta) in [0,1]^3 to space; must be orientation preserving (positive Jacobian).
  std::function<Vec3(double, double, double)> map = [](double x, double y, double z) { return Vec3{x, y, z}; };
  BlockCellShape shape = BlockCellShape::hexa;
  std::array<std::string, 6> patch_names{"imin", "imax", "jmin", "jmax", "kmin", "kmax"};
  // Optional: the patch of a boundary face from its side (0..5 as above) and centroid, for sides split
  // into several patches (e.g. symmetry ahead of a plate, wall along it). Empty result = patch_names[side].
  std::function<std::string(int side, const Vec3& centroid)> patch_of_face;
  std::string validate() const;  // empty when valid
};

Mesh block_mesh(const BlockMeshSpec& spec);

// Node (i, j, k) of the block's lattice: i + (ni+1) (j + (nj+1) k). Pyramid centre nodes follow.
inline Index block_node(const BlockMeshSpec& s, int i, int j, int k) {
  return static_cast<Index>(i + (s.ni + 1) * (j + (s.nj + 1) * k));
}

// Moves every node not on the block's boundary by a uniform random fraction (up to `fraction` of the
// local lattice spacing in each direction) of the neighbouring lattice spacing, reproducibly from `seed`;
// for free-stream and order-of-accuracy tests on irregular cells. `fraction` < 0.3 keeps cells valid for
// smooth maps.
void distort_block_interior(const BlockMeshSpec& spec, Mesh& mesh, double fraction, std::uint64_t seed);

}  // namespace wingrock::fullorder
