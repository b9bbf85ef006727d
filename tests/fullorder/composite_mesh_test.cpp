// The composite mesh: components as contiguous cell/node/patch ranges with "component:patch" names, the
// geometry of each component unchanged by the merge, rigid placement per component (centroids against the
// transform applied directly, volumes invariant), and the errors for bad component names.
#include <cmath>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/composite_mesh.hpp"

namespace wingrock::fullorder {
namespace {

Mesh box(int n, const Vec3& lo, const Vec3& hi, BlockCellShape shape = BlockCellShape::hexa) {
  BlockMeshSpec spec;
  spec.ni = spec.nj = spec.nk = n;
  spec.shape = shape;
  spec.map = [lo, hi](double a, double b, double c) {
    return Vec3{lo[0] + a * (hi[0] - lo[0]), lo[1] + b * (hi[1] - lo[1]), lo[2] + c * (hi[2] - lo[2])};
  };
  spec.patch_names = {"xmin", "xmax", "side", "side", "side", "side"};
  return block_mesh(spec);
}

std::vector<ComponentMesh> two_boxes() {
  std::vector<ComponentMesh> parts;
  parts.push_back({"background", box(4, {0, 0, 0}, {1, 1, 1})});
  parts.push_back({"inner", box(3, {-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}, BlockCellShape::tetra)});
  return parts;
}

TEST(CompositeMesh, RangesNamesAndGeometry) {
  const auto parts = two_boxes();
  const CompositeMesh composite(two_boxes());
  const Mesh& m = composite.mesh();
  ASSERT_EQ(composite.num_components(), 2u);
  const auto& bg = composite.components()[0];
  const auto& in = composite.components()[1];
  EXPECT_EQ(bg.first_cell, 0);
  EXPECT_EQ(bg.num_cells, 64);
  EXPECT_EQ(in.first_cell, 64);
  EXPECT_EQ(in.num_cells, 27 * 6);  // six tetrahedra per hexahedron
  EXPECT_EQ(in.first_node, 125);
  EXPECT_EQ(m.num_cells(), bg.num_cells + in.num_cells);
  EXPECT_EQ(m.num_nodes(), 125 + 64);
  ASSERT_EQ(m.patches().size(), 6u);
  EXPECT_EQ(m.patches()[0].name, "background:xmin");
  EXPECT_EQ(m.patches()[3].name, "inner:xmin");
  EXPECT_EQ(bg.first_patch, 0u);
  EXPECT_EQ(bg.num_patches, 3u);
  EXPECT_EQ(in.first_patch, 3u);
  EXPECT_EQ(in.num_patches, 3u);
  EXPECT_EQ(composite.patch_index("inner", "side"), 5u);
  EXPECT_EQ(CompositeMesh::patch_name("wing", "wing"), "wing:wing");
  EXPECT_EQ(composite.component_of_cell(63), 0u);
  EXPECT_EQ(composite.component_of_cell(64), 1u);
  EXPECT_EQ(composite.component_index("inner"), 1u);
  // Each component's cells keep their order and geometry (exact: the same node coordinates).
  for (std::size_t k = 0; k < 2; ++k) {
    const Mesh& part = parts[k].mesh;
    const auto& c = composite.components()[k];
    for (Index i = 0; i < part.num_cells(); ++i) {
      EXPECT_EQ(m.cell_volumes()[static_cast<std::size_t>(c.first_cell + i)], part.cell_volumes()[static_cast<std::size_t>(i)]);
      for (int d = 0; d < 3; ++d)
        EXPECT_EQ(m.cell_centroids()[static_cast<std::size_t>(c.first_cell + i)][d], part.cell_centroids()[static_cast<std::size_t>(i)][d]);
    }
    // Patch face counts carried over.
    for (std::size_t p = 0; p < part.patches().size(); ++p)
      EXPECT_EQ(m.patches()[c.first_patch + p].num_faces, part.patches()[p].num_faces);
  }
  // No face joins the components.
  for (Index f = 0; f < m.num_interior_faces(); ++f)
    EXPECT_EQ(composite.component_of_cell(m.face_owner(f)), composite.component_of_cell(m.face_neighbour(f)));
}

TEST(CompositeMesh, RigidPlacementPerComponent) {
  CompositeMesh composite(two_boxes());
  const RigidTransform t = RigidTransform::from_translation({0.5, 0.4, 0.6}) *
                           RigidTransform::rotation_about_axis({0, 0, 0}, {1.0, 2.0, 3.0}, 0.7);
  composite.place_component(1, t);
  const Mesh& m = composite.mesh();
  const Mesh& ref = composite.reference_mesh();
  const auto& in = composite.components()[1];
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto cs = static_cast<std::size_t>(c);
    const Vec3 expected = in.contains_cell(c) ? t.apply(ref.cell_centroids()[cs]) : ref.cell_centroids()[cs];
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(m.cell_centroids()[cs][d], expected[d], 1e-14);  // round-off of the geometry
    EXPECT_NEAR(m.cell_volumes()[cs], ref.cell_volumes()[cs], 1e-14 * ref.cell_volumes()[cs] + 1e-18);
  }
  // Back to identity: the reference geometry exactly.
  composite.place_components(std::vector<RigidTransform>(2));
  for (std::size_t i = 0; i < static_cast<std::size_t>(m.num_nodes()); ++i)
    for (int d = 0; d < 3; ++d) EXPECT_EQ(m.nodes()[i][d], ref.nodes()[i][d]);
  EXPECT_THROW(composite.place_components(std::vector<RigidTransform>(3)), std::invalid_argument);
}

TEST(CompositeMesh, BadNames) {
  auto expect_error = [](std::vector<ComponentMesh> parts, const std::string& text) {
    try {
      CompositeMesh c(std::move(parts));
      ADD_FAILURE() << "no error for " << text;
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  {
    auto parts = two_boxes();
    parts[1].name = "background";
    expect_error(std::move(parts), "duplicate component name 'background'");
  }
  {
    auto parts = two_boxes();
    parts[1].name = "in:ner";
    expect_error(std::move(parts), "component name 'in:ner' contains the separator ':'");
  }
  const CompositeMesh composite(two_boxes());
  try {
    composite.component_index("wing");
    ADD_FAILURE();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("no component 'wing' (components: 'background', 'inner')"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wingrock::fullorder
