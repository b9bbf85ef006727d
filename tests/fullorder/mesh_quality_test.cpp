#include "wingrock/fullorder/mesh_quality.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"

namespace wingrock::fullorder {
namespace {

// A uniform Cartesian block is orthogonal and unskewed, all volumes equal (exact references).
TEST(MeshQuality, CartesianBlockIsPerfect) {
  BlockMeshSpec spec;
  spec.ni = 4;
  spec.nj = 3;
  spec.nk = 2;
  const MeshQuality q = assess_mesh_quality(block_mesh(spec));
  EXPECT_NEAR(q.min_volume.value, 1.0 / 24.0, 1e-15);
  EXPECT_NEAR(q.max_volume.value, 1.0 / 24.0, 1e-15);
  EXPECT_NEAR(q.max_volume_ratio.value, 1.0, 1e-12);
  EXPECT_NEAR(q.max_non_orthogonality_deg.value, 0.0, 1e-6);
  EXPECT_NEAR(q.max_skewness.value, 0.0, 1e-12);
}

// A block sheared by x += s y: the i-faces are tilted by atan(s) against the cell-to-cell direction,
// which stays along x (reference: the shear angle, exactly). Skewness stays 0 (the line through the two
// centres passes through the face centroid by symmetry).
TEST(MeshQuality, ShearAngleIsTheNonOrthogonality) {
  BlockMeshSpec spec;
  spec.ni = 4;
  spec.nj = 4;
  spec.nk = 1;
  const double shear = 0.5;
  spec.map = [shear](double x, double y, double z) { return Vec3{x + shear * y, y, z}; };
  const MeshQuality q = assess_mesh_quality(block_mesh(spec));
  EXPECT_NEAR(q.max_non_orthogonality_deg.value, std::atan(shear) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(q.max_skewness.value, 0.0, 1e-12);
  EXPECT_NE(q.summary().find("non-orthogonality max 26.57 deg"), std::string::npos) << q.summary();
}

// Geometric stretching by a factor r per cell: the neighbour volume ratio is r (exact).
TEST(MeshQuality, StretchingRatio) {
  BlockMeshSpec spec;
  spec.ni = 6;
  const double r = 1.3;
  spec.map = [r](double x, double y, double z) {
    const double xi = x * 6.0;  // cell index coordinate
    return Vec3{(std::pow(r, xi) - 1.0) / (r - 1.0), y, z};
  };
  const MeshQuality q = assess_mesh_quality(block_mesh(spec));
  EXPECT_NEAR(q.max_volume_ratio.value, r, 1e-12);
}

}  // namespace
}  // namespace wingrock::fullorder
