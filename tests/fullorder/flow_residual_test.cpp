#include "wingrock/fullorder/flow_residual.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"

namespace wingrock::fullorder {
namespace {

Vec3 curved(double x, double y, double z) {
  return {2.0 * x + 0.2 * std::sin(std::numbers::pi * y), 1.5 * y + 0.1 * x * x, 0.8 * z + 0.1 * x * y};
}

Mesh distorted_mesh(BlockCellShape shape, std::uint64_t seed) {
  BlockMeshSpec spec;
  spec.ni = 6;
  spec.nj = 5;
  spec.nk = 4;
  spec.map = curved;
  spec.shape = shape;
  Mesh mesh = block_mesh(spec);
  distort_block_interior(spec, mesh, 0.25, seed);
  return mesh;
}

std::vector<PatchBoundary> all(BoundaryKind kind) {
  std::vector<PatchBoundary> b;
  for (const char* p : {"imin", "imax", "jmin", "jmax", "kmin", "kmax"}) b.push_back({p, kind});
  return b;
}

// max |R| over cells and equations for the uniform state w_inf.
double largest_uniform_flow_residual(const Mesh& mesh, const FlowVector& w_inf, const std::vector<PatchBoundary>& b,
                                     const SpatialOptions& options) {
  const Gas gas;
  FlowResidual residual(mesh, gas, w_inf, b, options);
  std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), conservative_from_primitive(w_inf, gas.gamma));
  std::vector<FlowVector> r(u.size());
  residual.evaluate(u, r);
  double worst = 0.0;
  for (const FlowVector& rc : r)
    for (double v : rc) worst = std::max(worst, std::abs(v));
  return worst;
}

struct Case {
  BlockCellShape shape;
  const char* flux;
  int order;
};

class FreeStream : public ::testing::TestWithParam<Case> {};

// Free-stream preservation: a uniform flow is an exact discrete steady state on any closed mesh (the face
// area vectors of every cell sum to zero). Reference: R = 0; tolerance 1e-12 of the flux scale
// (rho V^2 + p) |S| — round-off of the p |S| terms, p ~ 1e5.
TEST_P(FreeStream, UniformFlowIsPreservedToRoundOff) {
  const Mesh mesh = distorted_mesh(GetParam().shape, 3);
  const Gas gas;
  const double speed = 25.0, alpha = 20.0 * std::numbers::pi / 180.0;
  const FlowVector w_inf{1.225, speed * std::cos(alpha), 0.3, speed * std::sin(alpha), 101325.0};
  SpatialOptions options;
  options.flux = GetParam().flux;
  options.order = GetParam().order;
  FlowResidual residual(mesh, gas, w_inf, all(BoundaryKind::farfield), options);
  std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), conservative_from_primitive(w_inf, gas.gamma));
  std::vector<FlowVector> r(u.size());
  residual.evaluate(u, r);
  double area = 0.0;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Vec3& s = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
    area = std::max(area, std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]));
  }
  const double scale = (w_inf[0] * speed * speed + w_inf[4]) * area;
  double worst = 0.0;
  for (const FlowVector& rc : r)
    for (double v : rc) worst = std::max(worst, std::abs(v));
  EXPECT_LT(worst, 1e-12 * scale) << "max |R| = " << worst;
}

INSTANTIATE_TEST_SUITE_P(
    EveryCellTypeAndScheme, FreeStream,
    ::testing::Values(Case{BlockCellShape::hexa, "roe", 2}, Case{BlockCellShape::prism, "roe", 2},
                      Case{BlockCellShape::tetra, "roe", 2}, Case{BlockCellShape::pyramid, "roe", 2},
                      Case{BlockCellShape::hexa, "ausm+up", 2}, Case{BlockCellShape::tetra, "ausm+up", 2},
                      Case{BlockCellShape::tetra, "roe", 1}));

// Uniform flow along slip walls: the walls are planes y = 0 and y = 1.5 of an x-stretched channel and
// the flow is parallel to them, so the mirror ghost state equals the interior one. Reference R = 0.
TEST(FreeStream, PreservedAlongSlipWallsAndSymmetryPlanes) {
  BlockMeshSpec spec;
  spec.ni = 8;
  spec.nj = 4;
  spec.nk = 1;  // one cell thick
  spec.map = [](double x, double y, double z) { return Vec3{3.0 * x * x + x, 1.5 * y, 0.2 * z}; };
  spec.shape = BlockCellShape::prism;
  Mesh mesh = block_mesh(spec);
  distort_block_interior(spec, mesh, 0.25, 5);
  const FlowVector w_inf{1.225, 25.0, 0.0, 0.0, 101325.0};
  std::vector<PatchBoundary> b = {{"imin", BoundaryKind::farfield},  {"imax", BoundaryKind::farfield},
                                  {"jmin", BoundaryKind::slip_wall}, {"jmax", BoundaryKind::slip_wall},
                                  {"kmin", BoundaryKind::symmetry},  {"kmax", BoundaryKind::symmetry}};
  EXPECT_LT(largest_uniform_flow_residual(mesh, w_inf, b, SpatialOptions{}), 1e-12 * (1.225 * 625.0 + 101325.0));
}

// The same with the z planes empty (2-D: no flux through them). Reference: R = 0, tolerance as above.
TEST(FreeStream, PreservedWithEmptyPlanes) {
  BlockMeshSpec spec;
  spec.ni = 8;
  spec.nj = 4;
  spec.nk = 1;
  // Curved and skewed in the plane (distort_block_interior moves the two planes' nodes apart: not 2-D).
  spec.map = [](double x, double y, double z) {
    return Vec3{3.0 * x * x + x + 0.3 * std::sin(std::numbers::pi * y), 1.5 * y + 0.2 * x * x, 0.2 * z};
  };
  spec.shape = BlockCellShape::prism;
  Mesh mesh = block_mesh(spec);
  const FlowVector w_inf{1.225, 25.0, 3.0, 0.0, 101325.0};
  std::vector<PatchBoundary> b = {{"imin", BoundaryKind::farfield}, {"imax", BoundaryKind::farfield},
                                  {"jmin", BoundaryKind::farfield}, {"jmax", BoundaryKind::farfield},
                                  {"kmin", BoundaryKind::empty},    {"kmax", BoundaryKind::empty}};
  SpatialOptions options;
  options.model = FlowModel::navier_stokes;
  EXPECT_LT(largest_uniform_flow_residual(mesh, w_inf, b, options), 1e-12 * (1.225 * 634.0 + 101325.0));
}

// Empty planes are refused unless they are one pair of parallel planes with the flow in them; the error
// names the patch or the velocity.
TEST(FlowResidual, EmptyPlanesMustBeParallelAndHoldTheFlow) {
  const Mesh mesh = block_mesh(BlockMeshSpec{});
  std::vector<PatchBoundary> b = all(BoundaryKind::farfield);
  b[0].kind = BoundaryKind::empty;  // imin
  b[4].kind = BoundaryKind::empty;  // kmin
  try {
    FlowResidual residual(mesh, Gas{}, FlowVector{1.2, 10, 0, 0, 1e5}, b, SpatialOptions{});
    FAIL() << "an empty imin and kmin were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is not parallel to the other empty faces"), std::string::npos) << e.what();
  }
  {  // not an extrusion: the two planes' nodes moved apart
    BlockMeshSpec spec;
    spec.ni = spec.nj = 4;
    spec.nk = 1;
    Mesh twisted = block_mesh(spec);
    distort_block_interior(spec, twisted, 0.25, 3);
    b = all(BoundaryKind::farfield);
    b[4].kind = b[5].kind = BoundaryKind::empty;
    try {
      FlowResidual residual(twisted, Gas{}, FlowVector{1.2, 10, 0, 0, 1e5}, b, SpatialOptions{});
      FAIL() << "a twisted one-cell-thick mesh was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("not an extrusion"), std::string::npos) << e.what();
    }
  }
  b = all(BoundaryKind::farfield);
  b[4].kind = b[5].kind = BoundaryKind::empty;
  EXPECT_NO_THROW(FlowResidual(mesh, Gas{}, FlowVector{1.2, 10, 2, 0, 1e5}, b, SpatialOptions{}));
  try {
    FlowResidual residual(mesh, Gas{}, FlowVector{1.2, 10, 0, 1, 1e5}, b, SpatialOptions{});
    FAIL() << "a free stream across the empty planes was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("along their normal"), std::string::npos) << e.what();
  }
}

// Least-squares gradients reproduce a linear field exactly on every cell type (reference: the field's
// constant gradient; tolerance 1e-9 relative, conditioning of the distorted stencils).
TEST(LeastSquaresGradients, ExactForLinearFields) {
  for (BlockCellShape shape : {BlockCellShape::hexa, BlockCellShape::prism, BlockCellShape::tetra, BlockCellShape::pyramid}) {
    const Mesh mesh = distorted_mesh(shape, 9);
    const LeastSquaresGradients gradients(mesh);
    auto field = [](const Vec3& x) {
      FlowVector v;
      for (int k = 0; k < kFlowVariables; ++k) v[k] = 1.0 + (k + 1) * x[0] - 2.0 * k * x[1] + 0.5 * x[2];
      return v;
    };
    std::vector<FlowVector> w;
    for (const Vec3& x : mesh.cell_centroids()) w.push_back(field(x));
    std::vector<FlowVector> b;
    for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f)
      b.push_back(field(mesh.face_centroids()[static_cast<std::size_t>(f)]));
    std::vector<FlowGradient> g(w.size());
    gradients.compute(mesh, w, b, g);
    for (const FlowGradient& gc : g)
      for (int k = 0; k < kFlowVariables; ++k) {
        EXPECT_NEAR(gc[k][0], k + 1.0, 1e-9 * (k + 1));
        EXPECT_NEAR(gc[k][1], -2.0 * k, 1e-9 * (k + 1));
        EXPECT_NEAR(gc[k][2], 0.5, 1e-9);
      }
  }
}

TEST(FlowResidual, EveryPatchNeedsAConditionNamedInTheError) {
  const Mesh mesh = block_mesh(BlockMeshSpec{});
  std::vector<PatchBoundary> b = all(BoundaryKind::farfield);
  b.pop_back();
  try {
    FlowResidual residual(mesh, Gas{}, FlowVector{1.2, 10, 0, 0, 1e5}, b, SpatialOptions{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'kmax' has no boundary condition"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wingrock::fullorder
