// The quadratic boundary-face gradient fit reproduces the gradient of any quadratic field at the face
// centroids (exact reference: the analytic gradient), on randomly distorted tetrahedra and hexahedra with
// the vertex stencil; with the hexahedra's face stencil the fit is rank deficient and no face gets an
// operator (the documented fallback).
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/boundary_face_gradients.hpp"

namespace wingrock::fullorder {
namespace {

// phi = 1 + 2x - y + 0.5z + 3x^2 - 2xy + y^2 + 0.7 xz - 1.3 yz + 0.4 z^2 (one quadratic per component,
// scaled by the component index so the components differ).
double field(const Vec3& x, int q) {
  const double s = 1.0 + q;
  return s * (1.0 + 2.0 * x[0] - x[1] + 0.5 * x[2] + 3.0 * x[0] * x[0] - 2.0 * x[0] * x[1] + x[1] * x[1] +
              0.7 * x[0] * x[2] - 1.3 * x[1] * x[2] + 0.4 * x[2] * x[2]);
}
Vec3 gradient(const Vec3& x, int q) {
  const double s = 1.0 + q;
  return {s * (2.0 + 6.0 * x[0] - 2.0 * x[1] + 0.7 * x[2]), s * (-1.0 - 2.0 * x[0] + 2.0 * x[1] - 1.3 * x[2]),
          s * (0.5 + 0.7 * x[0] - 1.3 * x[1] + 0.8 * x[2])};
}

Mesh distorted(BlockCellShape shape, int n) {
  BlockMeshSpec spec;
  spec.ni = spec.nj = spec.nk = n;
  spec.shape = shape;
  spec.map = [](double x, double y, double z) {
    return Vec3{x + 0.05 * std::sin(2.0 * std::numbers::pi * y), y + 0.05 * std::sin(2.0 * std::numbers::pi * x), 0.5 * z};
  };
  Mesh mesh = block_mesh(spec);
  distort_block_interior(spec, mesh, 0.2, 7);
  return mesh;
}

// Largest error of the fitted face gradient over the faces with an operator, relative to the largest
// exact gradient; returns the number of faces with an operator through `fitted`.
double max_error(const Mesh& mesh, GradientStencil stencil, int& fitted) {
  const Index ni = mesh.num_interior_faces(), nf = mesh.num_faces();
  const LeastSquaresGradients cells(mesh, stencil);
  const BoundaryFaceGradients fit(mesh, cells, std::vector<bool>(static_cast<std::size_t>(nf - ni), true));
  std::vector<FlowVector> w, boundary;
  for (const Vec3& x : mesh.cell_centroids()) w.push_back({field(x, 0), field(x, 1), field(x, 2), field(x, 3), field(x, 4)});
  for (Index f = ni; f < nf; ++f) {
    const Vec3& x = mesh.face_centroids()[static_cast<std::size_t>(f)];
    boundary.push_back({field(x, 0), field(x, 1), field(x, 2), field(x, 3), field(x, 4)});
  }
  double error = 0.0, scale = 0.0;
  fitted = 0;
  for (Index b = 0; b < nf - ni; ++b) {
    if (!fit.has(b)) continue;
    ++fitted;
    const FlowGradient g = fit.compute(b, w, boundary);
    const Vec3& x = mesh.face_centroids()[static_cast<std::size_t>(b + ni)];
    for (int q = 0; q < kFlowVariables; ++q) {
      const Vec3 e = gradient(x, q);
      for (int d = 0; d < 3; ++d) {
        error = std::max(error, std::abs(g[q][d] - e[d]));
        scale = std::max(scale, std::abs(e[d]));
      }
    }
  }
  return error / scale;
}

// One layer of 6 x 6 hexahedra, and its boundary faces flagged on the i and j sides only (the k sides
// left to the caller: symmetry planes).
Mesh one_hexahedral_layer() {
  BlockMeshSpec spec;
  spec.ni = spec.nj = 6;
  spec.nk = 1;
  return block_mesh(spec);
}

std::vector<bool> side_flags(const Mesh& mesh) {
  std::vector<bool> flags;
  for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f) {
    const Vec3& n = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
    flags.push_back(std::abs(n[2]) < 1e-12);
  }
  return flags;
}

TEST(BoundaryFaceGradients, ExactForQuadraticFieldsOnTetrahedra) {
  const Mesh mesh = distorted(BlockCellShape::tetra, 4);
  int fitted = 0;
  const double e = max_error(mesh, GradientStencil::vertex, fitted);
  EXPECT_EQ(fitted, mesh.num_faces() - mesh.num_interior_faces());  // every boundary face has an operator
  EXPECT_LT(e, 1e-10);  // exact up to round-off (condition of the 9 x k fit times 1e-16)
}

TEST(BoundaryFaceGradients, ExactForQuadraticFieldsOnHexahedraWithTheVertexStencil) {
  const Mesh mesh = distorted(BlockCellShape::hexa, 4);
  int fitted = 0;
  const double e = max_error(mesh, GradientStencil::vertex, fitted);
  EXPECT_EQ(fitted, mesh.num_faces() - mesh.num_interior_faces());
  EXPECT_LT(e, 1e-10);
}

TEST(BoundaryFaceGradients, ExactForQuadraticFieldsOnHexahedraWithTheFaceStencil) {
  const Mesh mesh = distorted(BlockCellShape::hexa, 4);
  int fitted = 0;
  const double e = max_error(mesh, GradientStencil::face, fitted);
  EXPECT_EQ(fitted, mesh.num_faces() - mesh.num_interior_faces());  // the neighbours' boundary faces fill the stencil
  EXPECT_LT(e, 1e-10);
}

// One cell thick with the k sides not flagged (symmetry planes): a boundary hexahedron's face stencil has
// the owner, three face neighbours and two faces on the same side, 6 points for 9 unknowns, so no face
// gets an operator and the caller keeps its previous face gradient.
TEST(BoundaryFaceGradients, TooFewPointsGiveNoOperator) {
  const Mesh mesh = one_hexahedral_layer();
  const std::vector<bool> flags = side_flags(mesh);
  const BoundaryFaceGradients fit(mesh, LeastSquaresGradients(mesh, GradientStencil::face), flags);
  int fitted = 0;
  for (Index b = 0; b < mesh.num_faces() - mesh.num_interior_faces(); ++b) fitted += fit.has(b) ? 1 : 0;
  EXPECT_EQ(fitted, 0);
}

// Interior faces: the face-centred fit (value an unknown too, damping along the normal) reproduces the
// value and the gradient of any quadratic field at every interior face centroid; returns the largest
// error relative to the largest exact gradient (values relative to the largest value) and the number of
// faces with an operator through `fitted`.
double max_interior_error(const Mesh& mesh, GradientStencil stencil, int& fitted, double& value_error) {
  const Index ni = mesh.num_interior_faces(), nf = mesh.num_faces();
  const LeastSquaresGradients cells(mesh, stencil);
  const InteriorFaceGradients fit(mesh, cells, std::vector<bool>(static_cast<std::size_t>(nf - ni), true));
  std::vector<FlowVector> w, boundary;
  for (const Vec3& x : mesh.cell_centroids()) w.push_back({field(x, 0), field(x, 1), field(x, 2), field(x, 3), field(x, 4)});
  for (Index f = ni; f < nf; ++f) {
    const Vec3& x = mesh.face_centroids()[static_cast<std::size_t>(f)];
    boundary.push_back({field(x, 0), field(x, 1), field(x, 2), field(x, 3), field(x, 4)});
  }
  double error = 0.0, scale = 0.0, v_scale = 0.0;
  value_error = 0.0;
  fitted = 0;
  for (Index f = 0; f < ni; ++f) {
    if (!fit.has(f)) continue;
    ++fitted;
    FlowVector value;
    const FlowGradient g = fit.compute(f, w, boundary, value);
    const Vec3& x = mesh.face_centroids()[static_cast<std::size_t>(f)];
    for (int q = 0; q < kFlowVariables; ++q) {
      const Vec3 e = gradient(x, q);
      for (int d = 0; d < 3; ++d) {
        error = std::max(error, std::abs(g[q][d] - e[d]));
        scale = std::max(scale, std::abs(e[d]));
      }
      value_error = std::max(value_error, std::abs(value[q] - field(x, q)));
      v_scale = std::max(v_scale, std::abs(field(x, q)));
    }
  }
  value_error /= v_scale;
  return error / scale;
}

TEST(InteriorFaceGradients, ExactForQuadraticFieldsOnTetrahedra) {
  const Mesh mesh = distorted(BlockCellShape::tetra, 4);
  int fitted = 0;
  double value_error = 0.0;
  const double e = max_interior_error(mesh, GradientStencil::vertex, fitted, value_error);
  EXPECT_EQ(fitted, mesh.num_interior_faces());
  EXPECT_LT(e, 1e-10);
  EXPECT_LT(value_error, 1e-12);
}

TEST(InteriorFaceGradients, ExactForQuadraticFieldsOnPrismsWithTheFaceStencil) {
  const Mesh mesh = distorted(BlockCellShape::prism, 4);
  int fitted = 0;
  double value_error = 0.0;
  const double e = max_interior_error(mesh, GradientStencil::face, fitted, value_error);
  EXPECT_GT(fitted, 0);
  EXPECT_LT(e, 1e-10);
  EXPECT_LT(value_error, 1e-12);
}

// One hexahedral layer with the face stencil: every point of a face's fit lies in the layer's mid-plane,
// so no face gets an operator and the residual keeps the averaged face gradient (hexahedral MMS unchanged).
TEST(InteriorFaceGradients, PlanarStencilsGiveNoOperator) {
  const Mesh mesh = one_hexahedral_layer();
  const std::vector<bool> flags = side_flags(mesh);
  const InteriorFaceGradients fit(mesh, LeastSquaresGradients(mesh, GradientStencil::face), flags);
  int fitted = 0;
  for (Index f = 0; f < mesh.num_interior_faces(); ++f) fitted += fit.has(f) ? 1 : 0;
  EXPECT_EQ(fitted, 0);
}

// Cell gradients by the quadratic fit: exact for quadratic fields at every cell centre with an operator,
// every boundary face as data (distorted tetrahedra, vertex stencil).
TEST(CellQuadraticGradients, ExactForQuadraticFieldsOnTetrahedra) {
  const Mesh mesh = distorted(BlockCellShape::tetra, 4);
  const Index ni = mesh.num_interior_faces(), nf = mesh.num_faces();
  const auto nb = static_cast<std::size_t>(nf - ni);
  const CellQuadraticGradients fit(mesh, LeastSquaresGradients(mesh, GradientStencil::vertex), std::vector<bool>(nb, true),
                                   std::vector<bool>(nb, false));
  std::vector<FlowVector> w, boundary;
  for (const Vec3& x : mesh.cell_centroids()) w.push_back({field(x, 0), field(x, 1), field(x, 2), field(x, 3), field(x, 4)});
  for (Index f = ni; f < nf; ++f) {
    const Vec3& x = mesh.face_centroids()[static_cast<std::size_t>(f)];
    boundary.push_back({field(x, 0), field(x, 1), field(x, 2), field(x, 3), field(x, 4)});
  }
  std::vector<FlowGradient> g(w.size());
  fit.compute(w, boundary, g);
  double error = 0.0, scale = 0.0;
  int fitted = 0;
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    if (!fit.has(c)) continue;
    ++fitted;
    const Vec3& x = mesh.cell_centroids()[static_cast<std::size_t>(c)];
    for (int q = 0; q < kFlowVariables; ++q) {
      const Vec3 e = gradient(x, q);
      for (int d = 0; d < 3; ++d) {
        error = std::max(error, std::abs(g[static_cast<std::size_t>(c)][q][d] - e[d]));
        scale = std::max(scale, std::abs(e[d]));
      }
    }
  }
  EXPECT_EQ(fitted, mesh.num_cells());
  EXPECT_LT(error / scale, 1e-10);
}

// One tetrahedral layer between two symmetry planes (the MMS setting): the mirror images in the planes
// are exact data for a field that does not depend on z with zero normal velocity, and they give the fit
// its extent across the layer; the gradient is exact for quadratic fields in x and y.
TEST(CellQuadraticGradients, MirrorImagesInSymmetryPlanesAreExactData) {
  BlockMeshSpec spec;
  spec.ni = spec.nj = 6;
  spec.nk = 1;
  spec.shape = BlockCellShape::tetra;
  spec.map = [](double x, double y, double z) {
    return Vec3{x + 0.05 * std::sin(2.0 * std::numbers::pi * y), y + 0.05 * std::sin(2.0 * std::numbers::pi * x), z / 6.0};
  };
  const Mesh mesh = block_mesh(spec);
  const Index ni = mesh.num_interior_faces(), nf = mesh.num_faces();
  std::vector<bool> data, mirror;
  for (Index f = ni; f < nf; ++f) {
    const bool k_side = std::abs(mesh.face_area_vectors()[static_cast<std::size_t>(f)][2]) > 1e-12;
    data.push_back(!k_side);
    mirror.push_back(k_side);
  }
  const CellQuadraticGradients fit(mesh, LeastSquaresGradients(mesh, GradientStencil::vertex, {}, mirror), data, mirror);
  auto planar = [](const Vec3& x, int q) { return field({x[0], x[1], 0.0}, q); };
  std::vector<FlowVector> w, boundary;
  for (const Vec3& x : mesh.cell_centroids()) w.push_back({planar(x, 0), planar(x, 1), planar(x, 2), 0.0, planar(x, 4)});
  for (Index f = ni; f < nf; ++f) {
    const Vec3& x = mesh.face_centroids()[static_cast<std::size_t>(f)];
    boundary.push_back({planar(x, 0), planar(x, 1), planar(x, 2), 0.0, planar(x, 4)});
  }
  std::vector<FlowGradient> g(w.size());
  fit.compute(w, boundary, g);
  double error = 0.0, scale = 0.0;
  int fitted = 0;
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    if (!fit.has(c)) continue;
    ++fitted;
    const Vec3& x = mesh.cell_centroids()[static_cast<std::size_t>(c)];
    for (int q : {0, 1, 2, 4}) {
      const Vec3 e = gradient({x[0], x[1], 0.0}, q);
      const Vec3 exact{e[0], e[1], 0.0};
      for (int d = 0; d < 3; ++d) {
        error = std::max(error, std::abs(g[static_cast<std::size_t>(c)][q][d] - exact[d]));
        scale = std::max(scale, std::abs(exact[d]));
      }
    }
    for (int d = 0; d < 3; ++d) error = std::max(error, std::abs(g[static_cast<std::size_t>(c)][3][d]));
  }
  EXPECT_EQ(fitted, mesh.num_cells());
  EXPECT_LT(error / scale, 1e-10);
}

}  // namespace
}  // namespace wingrock::fullorder
