#include "wingrock/fullorder/grid_motion.hpp"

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
  spec.ni = 5;
  spec.nj = 4;
  spec.nk = 3;
  spec.map = curved;
  spec.shape = shape;
  Mesh mesh = block_mesh(spec);
  distort_block_interior(spec, mesh, 0.25, seed);
  return mesh;
}

// Rodrigues: x rotated by `angle` about the unit axis through `centre`, then translated.
Vec3 rigid(const Vec3& x, const Vec3& axis, double angle, const Vec3& centre, const Vec3& shift) {
  const Vec3 r{x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]};
  const double c = std::cos(angle), s = std::sin(angle);
  const double kr = axis[0] * r[0] + axis[1] * r[1] + axis[2] * r[2];
  const Vec3 kxr{axis[1] * r[2] - axis[2] * r[1], axis[2] * r[0] - axis[0] * r[2], axis[0] * r[1] - axis[1] * r[0]};
  Vec3 out;
  for (int d = 0; d < 3; ++d) out[d] = centre[d] + shift[d] + r[d] * c + kxr[d] * s + axis[d] * kr * (1.0 - c);
  return out;
}

const Vec3 kAxis = [] {
  const double n = std::sqrt(1.0 + 4.0 + 9.0);
  return Vec3{1.0 / n, 2.0 / n, 3.0 / n};
}();

std::vector<Vec3> rigid_positions(std::span<const Vec3> x0, double t) {
  std::vector<Vec3> x;
  for (const Vec3& p : x0) x.push_back(rigid(p, kAxis, 1.3 * std::sin(2.0 * t) + 0.7 * t, {1.0, 0.7, 0.2}, {0.5 * t, -0.3 * t * t, 0.2 * std::sin(t)}));
  return x;
}

// A smooth deformation that changes every cell's volume and warps the quadrilateral faces.
std::vector<Vec3> deformed_positions(std::span<const Vec3> x0, double t) {
  std::vector<Vec3> x;
  const double a = 0.08 * std::sin(3.0 * t);
  for (const Vec3& p : x0)
    x.push_back({p[0] + a * std::sin(1.7 * p[1] + 0.5 * p[2]), p[1] + a * std::cos(1.3 * p[0]) * p[2],
                 p[2] + a * std::sin(2.1 * p[0] + 0.9 * p[1])});
  return x;
}

std::vector<double> volumes_at(Mesh& mesh, const std::vector<Vec3>& x) {
  mesh.move_nodes(x);
  return {mesh.cell_volumes().begin(), mesh.cell_volumes().end()};
}

class SweptVolumes : public ::testing::TestWithParam<BlockCellShape> {};

// Reference: the cell volumes Mesh computes at both positions (its own tetrahedral decomposition, an
// independent formula). The swept volumes of a cell's faces add up to its volume change; tolerance 1e-13
// of the largest cell volume (round-off of sums of O(V) terms) for large rigid and deforming jumps.
TEST_P(SweptVolumes, AddUpToEveryCellsVolumeChange) {
  Mesh mesh = distorted_mesh(GetParam(), 7);
  const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
  for (int motion = 0; motion < 2; ++motion) {
    const std::vector<Vec3> a = motion == 0 ? rigid_positions(x0, 0.1) : deformed_positions(x0, 0.2);
    const std::vector<Vec3> b = motion == 0 ? rigid_positions(x0, 0.9) : deformed_positions(x0, 0.5);
    const std::vector<double> va = volumes_at(mesh, a), vb = volumes_at(mesh, b);
    const std::vector<double> swept = face_swept_volumes(mesh, a, b);
    std::vector<double> sum(va.size(), 0.0);
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      sum[static_cast<std::size_t>(mesh.face_owner(f))] += swept[static_cast<std::size_t>(f)];
      if (mesh.face_neighbour(f) >= 0) sum[static_cast<std::size_t>(mesh.face_neighbour(f))] -= swept[static_cast<std::size_t>(f)];
    }
    double vmax = 0.0, worst = 0.0, change = 0.0;
    for (std::size_t c = 0; c < va.size(); ++c) {
      vmax = std::max(vmax, va[c]);
      change = std::max(change, std::abs(vb[c] - va[c]));
      worst = std::max(worst, std::abs(sum[c] - (vb[c] - va[c])));
    }
    EXPECT_LT(worst, 1e-13 * vmax) << (motion == 0 ? "rigid" : "deforming") << ": max defect " << worst;
    if (motion == 1) EXPECT_GT(change, 1e-3 * vmax);  // the deformation really changes volumes
  }
}

INSTANTIATE_TEST_SUITE_P(EveryCellType, SweptVolumes,
                         ::testing::Values(BlockCellShape::hexa, BlockCellShape::prism, BlockCellShape::tetra,
                                           BlockCellShape::pyramid));

// Uniform translation d: every fan triangle keeps its area vector, so dV_f = d . S_f exactly (reference),
// tolerance 1e-14 of |d| |S|.
TEST(SweptVolumes, TranslationSweepsDisplacementDotArea) {
  Mesh mesh = distorted_mesh(BlockCellShape::pyramid, 3);
  const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
  const Vec3 d{0.3, -0.2, 0.45};
  std::vector<Vec3> x1 = x0;
  for (Vec3& p : x1)
    for (int k = 0; k < 3; ++k) p[k] += d[k];
  const std::vector<double> swept = face_swept_volumes(mesh, x0, x1);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Vec3& s = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
    const double area = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    EXPECT_NEAR(swept[static_cast<std::size_t>(f)], d[0] * s[0] + d[1] * s[1] + d[2] * s[2], 1e-14 * 0.6 * area) << "face " << f;
  }
}

// The discrete GCL of BDF1 and BDF2: zero to round-off (reference 0; tolerance 1e-12 of V/dt) for rigid and
// deforming motion on every cell type.
TEST(GridVelocities, SatisfyTheDiscreteGclToRoundOff) {
  for (BlockCellShape shape : {BlockCellShape::hexa, BlockCellShape::prism, BlockCellShape::tetra, BlockCellShape::pyramid}) {
    Mesh mesh = distorted_mesh(shape, 11);
    const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
    for (int motion = 0; motion < 2; ++motion) {
      auto at = [&](double t) { return motion == 0 ? rigid_positions(x0, t) : deformed_positions(x0, t); };
      const double dt = 0.05, t = 0.4;
      const std::vector<double> vm = volumes_at(mesh, at(t - dt)), vn = volumes_at(mesh, at(t));
      const std::vector<Vec3> xm = at(t - dt), xn = at(t);
      mesh.move_nodes(at(t + dt));
      double vmax = 0.0;
      for (double v : mesh.cell_volumes()) vmax = std::max(vmax, v);
      for (int order = 1; order <= 2; ++order) {
        const GridVelocities g = grid_velocities(mesh, xn, order == 2 ? std::span<const Vec3>(xm) : std::span<const Vec3>{}, dt);
        const std::vector<double> defect =
            gcl_defect(mesh, g.normal_speeds, vn, order == 2 ? std::span<const double>(vm) : std::span<const double>{}, dt);
        double worst = 0.0;
        for (double d : defect) worst = std::max(worst, std::abs(d));
        EXPECT_LT(worst, 1e-12 * vmax / dt) << "shape " << static_cast<int>(shape)
                                             << " motion " << motion << " BDF" << order;
      }
    }
  }
}

// Rigid rotation at rate omega about an axis: the boundary face velocities approach omega x r at the
// face centroid (reference, the analytic rigid-body velocity), with the BDF2 truncation error
// O(omega^3 r dt^2) (tolerance 0.05 omega |r|_max at omega dt = 0.02), and their normal components equal the
// face normal speeds exactly (1e-12 of the largest speed).
TEST(GridVelocities, BoundaryFaceVelocitiesOfARotationAreTheRigidBodyVelocity) {
  Mesh mesh = distorted_mesh(BlockCellShape::hexa, 5);
  const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
  const double omega = 2.0, dt = 0.01, t = 0.3;
  const Vec3 centre{0.0, 0.0, 0.0};
  auto at = [&](double time) {
    std::vector<Vec3> x;
    for (const Vec3& p : x0) x.push_back(rigid(p, kAxis, omega * time, centre, {0, 0, 0}));
    return x;
  };
  const std::vector<Vec3> xm = at(t - dt), xn = at(t);
  mesh.move_nodes(at(t + dt));
  const GridVelocities g = grid_velocities(mesh, xn, xm, dt);
  const Index ni = mesh.num_interior_faces();
  double rmax = 0.0, vmax = 0.0, worst = 0.0, worst_normal = 0.0;
  for (Index f = ni; f < mesh.num_faces(); ++f) {
    const auto fi = static_cast<std::size_t>(f);
    const Vec3& r = mesh.face_centroids()[fi];
    const Vec3 w{omega * (kAxis[1] * r[2] - kAxis[2] * r[1]), omega * (kAxis[2] * r[0] - kAxis[0] * r[2]),
                 omega * (kAxis[0] * r[1] - kAxis[1] * r[0])};
    const Vec3& v = g.boundary_face_velocities[static_cast<std::size_t>(f - ni)];
    const Vec3& s = mesh.face_area_vectors()[fi];
    const double area = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    rmax = std::max(rmax, std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]));
    vmax = std::max(vmax, std::abs(g.normal_speeds[fi]));
    worst = std::max(worst, std::sqrt((v[0] - w[0]) * (v[0] - w[0]) + (v[1] - w[1]) * (v[1] - w[1]) + (v[2] - w[2]) * (v[2] - w[2])));
    worst_normal = std::max(worst_normal, std::abs((v[0] * s[0] + v[1] * s[1] + v[2] * s[2]) / area - g.normal_speeds[fi]));
  }
  EXPECT_LT(worst, 0.05 * omega * rmax) << "max |v - omega x r| = " << worst;
  EXPECT_LT(worst_normal, 1e-12 * vmax);
}

TEST(GridVelocities, RejectsANonPositiveStepAndWrongSizes) {
  Mesh mesh = distorted_mesh(BlockCellShape::hexa, 1);
  const std::vector<Vec3> x(mesh.nodes().begin(), mesh.nodes().end());
  EXPECT_THROW(grid_velocities(mesh, x, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(face_swept_volumes(mesh, x, std::span<const Vec3>(x).first(3)), std::invalid_argument);
}

}  // namespace
}  // namespace wingrock::fullorder
