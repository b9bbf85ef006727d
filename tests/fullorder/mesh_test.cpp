#include "wingrock/fullorder/mesh.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"

namespace wingrock::fullorder {
namespace {

struct ShapeCase {
  BlockCellShape shape;
  int cells_per_hexa;
};

class BlockMeshShapes : public ::testing::TestWithParam<ShapeCase> {};

// A smooth, non-affine map of the unit cube onto a sheared, curved block (positive Jacobian).
Vec3 curved(double x, double y, double z) {
  return {x + 0.1 * std::sin(std::numbers::pi * y), 0.8 * y + 0.05 * x * x, 0.5 * z + 0.1 * x * y};
}

// Closure: sum over a cell's faces of its outward area vectors is zero — the discrete identity behind
// free-stream preservation. Reference 0; tolerance 1e-14 of the cell's face-area scale (round-off).
TEST_P(BlockMeshShapes, CellsAreClosedOnDistortedMeshes) {
  BlockMeshSpec spec;
  spec.ni = 5;
  spec.nj = 4;
  spec.nk = 3;
  spec.map = curved;
  spec.shape = GetParam().shape;
  Mesh mesh = block_mesh(spec);
  distort_block_interior(spec, mesh, 0.25, 7);
  ASSERT_EQ(mesh.num_cells(), 60 * GetParam().cells_per_hexa);

  std::vector<Vec3> sum(static_cast<std::size_t>(mesh.num_cells()), Vec3{0, 0, 0});
  std::vector<double> scale(static_cast<std::size_t>(mesh.num_cells()), 0.0);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Vec3& s = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
    const double area = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int d = 0; d < 3; ++d) sum[static_cast<std::size_t>(mesh.face_owner(f))][d] += s[d];
    scale[static_cast<std::size_t>(mesh.face_owner(f))] += area;
    if (mesh.face_neighbour(f) >= 0) {
      for (int d = 0; d < 3; ++d) sum[static_cast<std::size_t>(mesh.face_neighbour(f))][d] -= s[d];
      scale[static_cast<std::size_t>(mesh.face_neighbour(f))] += area;
    }
  }
  for (Index c = 0; c < mesh.num_cells(); ++c)
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(sum[static_cast<std::size_t>(c)][d], 0.0, 1e-14 * scale[c]) << c;
}

// The boundary of the unit cube stays planar under interior distortion, so the cells fill exactly the
// unit cube: total volume 1 and first moment 1/2 per axis (exact; tolerance 1e-13 round-off).
TEST_P(BlockMeshShapes, VolumesAndCentroidsFillTheDomainExactly) {
  BlockMeshSpec spec;
  spec.ni = 4;
  spec.nj = 3;
  spec.nk = 5;
  spec.shape = GetParam().shape;
  Mesh mesh = block_mesh(spec);
  distort_block_interior(spec, mesh, 0.25, 11);
  double volume = 0.0;
  Vec3 moment{0, 0, 0};
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const double v = mesh.cell_volumes()[static_cast<std::size_t>(c)];
    EXPECT_GT(v, 0.0);
    volume += v;
    for (int d = 0; d < 3; ++d) moment[d] += v * mesh.cell_centroids()[static_cast<std::size_t>(c)][d];
  }
  EXPECT_NEAR(volume, 1.0, 1e-13);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(moment[d], 0.5, 1e-13);
}

// Patch areas of the unit cube: each side has area 1 with its normal along -/+ the axis (exact).
TEST_P(BlockMeshShapes, PatchesCoverTheSidesWithOutwardNormals) {
  BlockMeshSpec spec;
  spec.ni = 3;
  spec.nj = 2;
  spec.nk = 2;
  spec.shape = GetParam().shape;
  const Mesh mesh = block_mesh(spec);
  ASSERT_EQ(mesh.patches().size(), 6u);
  for (std::size_t p = 0; p < 6; ++p) {
    const BoundaryPatch& patch = mesh.patches()[p];
    EXPECT_EQ(patch.name, spec.patch_names[p]);
    Vec3 total{0, 0, 0};
    for (Index f = patch.first_face; f < patch.first_face + patch.num_faces; ++f) {
      EXPECT_EQ(mesh.face_neighbour(f), -1);
      for (int d = 0; d < 3; ++d) total[d] += mesh.face_area_vectors()[static_cast<std::size_t>(f)][d];
    }
    const int axis = static_cast<int>(p / 2);
    const double sign = p % 2 == 0 ? -1.0 : 1.0;
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(total[d], d == axis ? sign : 0.0, 1e-14) << "patch " << patch.name;
  }
  const BoundaryPatch& last = mesh.patches().back();
  EXPECT_EQ(last.first_face + last.num_faces, mesh.num_faces());
}

std::string shape_name(const ::testing::TestParamInfo<ShapeCase>& info) {
  static const char* const names[] = {"hexa", "prism", "tetra", "pyramid"};
  return names[static_cast<int>(info.param.shape)];
}

INSTANTIATE_TEST_SUITE_P(EveryCellType, BlockMeshShapes,
                         ::testing::Values(ShapeCase{BlockCellShape::hexa, 1}, ShapeCase{BlockCellShape::prism, 2},
                                           ShapeCase{BlockCellShape::tetra, 6},
                                           ShapeCase{BlockCellShape::pyramid, 6}),
                         shape_name);

// Interior faces: owner < neighbour, sorted (upper-triangular order); every cell has its type's faces.
TEST(Mesh, FaceOrderAndCounts) {
  BlockMeshSpec spec;
  spec.ni = 3;
  spec.nj = 3;
  spec.nk = 2;
  const Mesh mesh = block_mesh(spec);
  // Interior faces of an ni x nj x nk hexa block: (ni-1) nj nk + ni (nj-1) nk + ni nj (nk-1).
  EXPECT_EQ(mesh.num_interior_faces(), 2 * 3 * 2 + 3 * 2 * 2 + 3 * 3 * 1);
  EXPECT_EQ(mesh.num_faces() - mesh.num_interior_faces(), 2 * (3 * 3 + 3 * 2 + 3 * 2));
  for (Index f = 0; f + 1 < mesh.num_interior_faces(); ++f) {
    EXPECT_LT(mesh.face_owner(f), mesh.face_neighbour(f));
    EXPECT_TRUE(mesh.face_owner(f) < mesh.face_owner(f + 1) ||
                (mesh.face_owner(f) == mesh.face_owner(f + 1) && mesh.face_neighbour(f) < mesh.face_neighbour(f + 1)));
  }
}

TEST(Mesh, RefusesAnInvertedCellNamingItsLocation) {
  BlockMeshSpec spec;
  spec.ni = 2;
  spec.nj = 2;
  spec.nk = 2;
  Mesh mesh = block_mesh(spec);
  std::vector<Vec3> nodes(mesh.nodes().begin(), mesh.nodes().end());
  nodes[static_cast<std::size_t>(block_node(spec, 1, 1, 1))] = {1.6, 1.6, 1.6};  // pushes the centre node out
  try {
    mesh.move_nodes(nodes);
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("inverted"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("near ("), std::string::npos) << e.what();
  }
}

TEST(Mesh, RefusesUndeclaredBoundaryFaces) {
  MeshBuilder builder({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  const Index tet[4] = {0, 1, 2, 3};
  builder.add_cell(CellType::tetra, tet);
  const Index bottom[3] = {0, 2, 1};
  builder.add_boundary_face(bottom, "wall");
  EXPECT_THROW(std::move(builder).build(), MeshError);
}

TEST(Mesh, UnknownPatchNameListsTheKnownOnes) {
  const Mesh mesh = block_mesh(BlockMeshSpec{});
  try {
    mesh.patch_index("farfield");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("imin, imax"), std::string::npos);
  }
}

}  // namespace
}  // namespace wingrock::fullorder
