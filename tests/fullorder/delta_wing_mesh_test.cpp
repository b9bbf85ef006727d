// The built-in delta-wing grids: every level valid (positive volumes, hexahedra only), closed wing surface,
// planform area against the exact planform, wetted area against an independent quadrature of the analytic
// surface, flap patches against their exact planform, level sizes, free-stream preservation.
#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/flow_residual.hpp"
#include "wingrock/fullorder/mesh_quality.hpp"

namespace wingrock::fullorder {
namespace {

struct SurfaceMeasures {
  Vec3 area_vector_sum{0.0, 0.0, 0.0};  // sum of the wall faces' area vectors
  double wetted = 0.0;                  // sum of |S|
  double upper_projection = 0.0;        // sum of S_z over the faces with S_z > 0 (planform projection)
  Index faces = 0;
};

SurfaceMeasures measure(const Mesh& mesh, const std::vector<std::string>& patches) {
  SurfaceMeasures m;
  for (const BoundaryPatch& p : mesh.patches()) {
    if (std::find(patches.begin(), patches.end(), p.name) == patches.end()) continue;
    for (Index f = p.first_face; f < p.first_face + p.num_faces; ++f) {
      const Vec3& s = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
      for (int d = 0; d < 3; ++d) m.area_vector_sum[d] += s[d];
      m.wetted += std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
      // Area vectors point out of the fluid cell, into the wing: the upper surface's point down.
      if (s[2] < 0.0) m.upper_projection += -s[2];
      ++m.faces;
    }
  }
  return m;
}

// The lattice holds the semi-span at min_semi_span up to x_min = min_semi_span / tan(apex half-angle) and
// joins the true leading edge at the first lattice station past x_min: the extra planform area is below
// 2 min_semi_span (x_min + 2 dx_apex), dx_apex the first chordwise cell on the wing.
double truncated_apex_bound(const Mesh& mesh, const DeltaWingSpec& spec) {
  double first = 1e9;
  for (const Vec3& p : mesh.nodes())
    if (p[0] > 1e-12) first = std::min(first, p[0]);
  const double x_min = spec.min_semi_span * spec.kink_x() / spec.semi_span();
  return 2.0 * spec.min_semi_span * (x_min + 2.0 * first);
}

bool has_patch(const Mesh& mesh, const std::string& name) {
  for (const BoundaryPatch& p : mesh.patches())
    if (p.name == name) return true;
  return false;
}

// Wetted area of the analytic surface z = +-h(x, y) plus the flat tips of height edge_thickness around the
// planform, by midpoint quadrature of sqrt(1 + |grad h|^2) on an n x n grid in (x, eta) with central
// differences of delta_wing_half_thickness (independent of the lattice).
double analytic_wetted_area(const DeltaWingSpec& s, int n) {
  double area = 0.0;
  const double c = s.root_chord;
  for (int a = 0; a < n; ++a) {
    const double x = c * (a + 0.5) / n;
    const double se = std::max(s.min_semi_span, std::min(s.semi_span(), x * s.semi_span() / s.kink_x()));
    const double dy = 2.0 * se / n;
    for (int bq = 0; bq < n; ++bq) {
      const double y = -se + dy * (bq + 0.5);
      const double e = 1e-7;
      const double hx = (delta_wing_half_thickness(s, x + e, y) - delta_wing_half_thickness(s, x - e, y)) / (2 * e);
      const double hy = (delta_wing_half_thickness(s, x, y + e) - delta_wing_half_thickness(s, x, y - e)) / (2 * e);
      area += 2.0 * std::sqrt(1.0 + hx * hx + hy * hy) * (c / n) * dy;
    }
  }
  // Tips: the perimeter (two side edges, truncated apex, trailing edge) times the edge thickness.
  const double side = std::hypot(s.kink_x(), s.semi_span()) + s.tip_chord;
  area += s.edge_thickness * (2.0 * side + s.span + 2.0 * s.min_semi_span);
  return area;
}

// Uniform flow (M 0.2, alpha 20 deg, sideslip 5 deg) with every patch a characteristic far field at the
// free stream: the discrete residual vanishes when every cell is closed. Returns the largest residual of a
// cell over its own flux scale (rho V^2 + p) max_f |S_f| (the round-off of summing its face fluxes).
double free_stream_residual(const Mesh& mesh) {
  Gas gas;
  const double v = 0.2 * std::sqrt(1.4 * 101325.0 / 1.225), a = 20.0 * M_PI / 180.0, b = 5.0 * M_PI / 180.0;
  const FlowVector w{1.225, v * std::cos(a) * std::cos(b), -v * std::sin(b), v * std::sin(a) * std::cos(b), 101325.0};
  std::vector<PatchBoundary> boundaries;
  for (const BoundaryPatch& p : mesh.patches()) boundaries.push_back({p.name, BoundaryKind::farfield});
  SpatialOptions options;
  FlowResidual residual(mesh, gas, w, boundaries, options);
  std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), conservative_from_primitive(w, gas.gamma));
  std::vector<FlowVector> r(u.size());
  residual.evaluate(u, r);
  std::vector<double> max_s(u.size(), 0.0);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Vec3& s = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
    const double a = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (Index c : {mesh.face_owner(f), mesh.face_neighbour(f)})
      if (c >= 0) max_s[static_cast<std::size_t>(c)] = std::max(max_s[static_cast<std::size_t>(c)], a);
  }
  double worst = 0.0;
  for (std::size_t c = 0; c < r.size(); ++c)
    for (double x : r[c]) worst = std::max(worst, std::abs(x) / ((1.225 * v * v + 101325.0) * max_s[c]));
  return worst;
}

void report(const char* name, const Mesh& mesh, double seconds) {
  const MeshQuality q = assess_mesh_quality(mesh);
  std::printf("  %-22s cells %8d  build %.1f s  min vol %.3e  max non-orth %.1f deg (mean %.1f)  max skew %.2f  "
              "max vol ratio %.1f\n",
              name, mesh.num_cells(), seconds, q.min_volume.value, q.max_non_orthogonality_deg.value,
              q.mean_non_orthogonality_deg, q.max_skewness.value, q.max_volume_ratio.value);
  std::printf("    worst non-orth at (%.4f, %.4f, %.4f); worst skew at (%.4f, %.4f, %.4f)\n",
              q.max_non_orthogonality_deg.location[0], q.max_non_orthogonality_deg.location[1],
              q.max_non_orthogonality_deg.location[2], q.max_skewness.location[0], q.max_skewness.location[1],
              q.max_skewness.location[2]);
  EXPECT_GT(q.min_volume.value, 0.0);
}

Mesh timed(const DeltaWingSpec& spec, double* seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  Mesh mesh = delta_wing_mesh(spec);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return mesh;
}

TEST(DeltaWingSpec, PresetsAreValidAndMatchTheSeeds) {
  const DeltaWingSpec sharp = delta80_spec("sharp"), rounded = delta80_spec("rounded"), d65 = delta65_spec();
  EXPECT_EQ(sharp.validate(), "");
  EXPECT_EQ(rounded.validate(), "");
  EXPECT_EQ(d65.validate(), "");
  // Seed 002 Table 1: S = 0.211 m^2 (0.5 c b = 0.21119); seeds 000/001: c = 0.482 m, b = 0.382 m.
  EXPECT_NEAR(sharp.planform_area(), 0.211, 0.0005);
  EXPECT_NEAR(d65.planform_area(), 0.5 * 0.382 * (0.482 + 0.482 - 0.191 / std::tan(25.0 * M_PI / 180.0)), 1e-12);
  EXPECT_NEAR(sharp.sweep_deg, 80.0, 0.1);
  EXPECT_THROW(delta80_spec("blunt"), MeshError);
  DeltaWingSpec bad = sharp;
  bad.sweep_deg = 75.0;
  EXPECT_NE(bad.validate().find("sweep_deg"), std::string::npos) << bad.validate();
  bad = sharp;
  bad.edge_thickness = 0.0;
  EXPECT_NE(bad.validate().find("edge_thickness"), std::string::npos);
  bad = d65;
  bad.flaps.deflection_deg = 5.0;
  EXPECT_NE(bad.validate().find("flaps.deflection_deg"), std::string::npos);
  EXPECT_EQ(parse_mesh_level("medium"), MeshLevel::medium);
  EXPECT_THROW(parse_mesh_level("ultra"), MeshError);
}

TEST(DeltaWingSpec, HalfThicknessShapes) {
  const DeltaWingSpec sharp = delta80_spec("sharp"), rounded = delta80_spec("rounded");
  // Mid-wing, on the root: the full thickness.
  EXPECT_DOUBLE_EQ(delta_wing_half_thickness(sharp, 0.6, 0.0), 0.00625);
  // 5 mm inboard of the leading edge, normal to it: bevel e/2 + d tan 20 deg; arc sqrt(r^2 - (r - d)^2).
  const double mu = std::atan2(sharp.semi_span(), sharp.root_chord), x = 0.6, s = x * std::tan(mu), d = 0.005;
  const double y = s - d / std::cos(mu);
  EXPECT_NEAR(delta_wing_half_thickness(sharp, x, y), 0.00025 + d * std::tan(20.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(delta_wing_half_thickness(rounded, x, y), std::sqrt(0.00625 * 0.00625 - (0.00625 - d) * (0.00625 - d)), 1e-12);
  // Outside the planform: the flat tip's half height.
  EXPECT_DOUBLE_EQ(delta_wing_half_thickness(sharp, 1.2, 0.0), 0.00025);
  EXPECT_DOUBLE_EQ(delta_wing_half_thickness(sharp, 0.6, 0.2), 0.00025);
}

// Coarse 80-degree sharp wing: the Euler grid of the vortex-lift study.
TEST(DeltaWingMesh, Delta80SharpCoarse) {
  const DeltaWingSpec spec = delta80_spec("sharp");
  double seconds = 0.0;
  const Mesh mesh = timed(spec, &seconds);
  report("delta80 sharp coarse", mesh, seconds);
  EXPECT_TRUE(has_patch(mesh, "wing"));
  EXPECT_TRUE(has_patch(mesh, "farfield"));
  EXPECT_FALSE(has_patch(mesh, "flap_port"));
  for (Index c = 0; c < mesh.num_cells(); ++c) ASSERT_EQ(mesh.cell_type(c), CellType::hexa);
  EXPECT_LE(mesh.num_cells(), 150000);
  const SurfaceMeasures wing = measure(mesh, {"wing"});
  // Closed surface: the area vectors sum to zero up to round-off (1e-13 of the wetted area).
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(wing.area_vector_sum[d]), 1e-13 * wing.wetted) << "axis " << d;
  // Planform: the lattice's leading edge is straight between its nodes, so the projection differs from
  // 0.5 c b only by the truncated apex (at most 2 min_semi_span (x_min + 2 dx_apex), apex_bound).
  const double apex_bound = truncated_apex_bound(mesh, spec);
  std::printf("  planform projection %.8f m^2, exact %.8f m^2 (apex bound %.2e)\n", wing.upper_projection,
              spec.planform_area(), apex_bound);
  EXPECT_NEAR(wing.upper_projection, spec.planform_area(), apex_bound);
  EXPECT_GE(wing.upper_projection, spec.planform_area() - 1e-12);
  // Free-stream preservation to round-off: 1e-11 of each cell's flux scale (measured 1.2e-12; cells of
  // aspect ratio up to ~1e4, 5 m from the origin, sum their face fluxes with that cancellation).
  const double fs = free_stream_residual(mesh);
  std::printf("  free-stream residual %.2e of (rho V^2 + p) max|S| (worst cell)\n", fs);
  EXPECT_LT(fs, 1e-11);
}

// cells_scale thins the lattice counts (campaign grids below coarse): the counts follow the rounding rule
// (x 12+32+14 -> 9+24+11, y 2 (14+10) -> 2 (11+8), z 2 (12+6)+1 -> 2 (9+5)+1 at 0.75, minus the wing's
// cells), and the wing stays exact: closed surface, planform within the truncated-apex bound, free stream.
TEST(DeltaWingMesh, CellsScaleThinsTheLatticeAndKeepsTheWing) {
  DeltaWingSpec spec = delta80_spec("sharp");
  spec.cells_scale = 0.75;
  double seconds = 0.0;
  const Mesh mesh = timed(spec, &seconds);
  report("delta80 sharp coarse, cells_scale 0.75", mesh, seconds);
  EXPECT_EQ(mesh.num_cells(), 44 * 38 * 29 - 24 * 22 * 1);
  const SurfaceMeasures wing = measure(mesh, {"wing"});
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(wing.area_vector_sum[d]), 1e-13 * wing.wetted) << "axis " << d;
  EXPECT_NEAR(wing.upper_projection, spec.planform_area(), truncated_apex_bound(mesh, spec));
  EXPECT_LT(free_stream_residual(mesh), 1e-11);
  spec.cells_scale = 0.3;
  EXPECT_NE(spec.validate().find("cells_scale"), std::string::npos);
}

TEST(DeltaWingMesh, Delta80RoundedCoarseAndOversetExtent) {
  DeltaWingSpec spec = delta80_spec("rounded");
  double seconds = 0.0;
  const Mesh mesh = timed(spec, &seconds);
  report("delta80 rounded coarse", mesh, seconds);
  const SurfaceMeasures wing = measure(mesh, {"wing"});
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(wing.area_vector_sum[d]), 1e-13 * wing.wetted);
  const double apex_bound = truncated_apex_bound(mesh, spec);
  EXPECT_NEAR(wing.upper_projection, spec.planform_area(), apex_bound);
  // The overset near-body grid (seed 002: ~1 c around the wing, 4 c downstream): same lattice, small box.
  spec.extent = {1.0, 4.0, 1.0, 1.0};
  const Mesh near_body = timed(spec, &seconds);
  report("delta80 rounded overset", near_body, seconds);
  EXPECT_EQ(near_body.num_cells(), mesh.num_cells());
  double xmin = 1e9, xmax = -1e9, zmax = -1e9;
  for (const Vec3& p : near_body.nodes()) {
    xmin = std::min(xmin, p[0]);
    xmax = std::max(xmax, p[0]);
    zmax = std::max(zmax, p[2]);
  }
  EXPECT_NEAR(xmin, -1.0 * spec.root_chord, 1e-12);
  EXPECT_NEAR(xmax, 5.0 * spec.root_chord, 1e-12);
  EXPECT_NEAR(zmax, 1.0 * spec.root_chord, 1e-12);
  const double fs = free_stream_residual(near_body);
  EXPECT_LT(fs, 1e-11);
}

// outer_spacing caps the outer blocks' cells: the largest step between face-neighbour centroids (the mean
// of two cell sizes along a lattice line) falls from the level's ~0.5 m to within 5 % of the cap (the
// outboard lattice lines are not straight in x), and the wing and the extent are unchanged.
TEST(DeltaWingMesh, OuterSpacingCapsTheOuterCells) {
  DeltaWingSpec spec = delta80_spec("sharp");
  spec.cells_scale = 0.75;
  spec.extent = {0.5, 1.5, 0.7, 0.7};
  auto largest_step = [](const Mesh& m) {
    double worst = 0.0;
    for (Index f = 0; f < m.num_interior_faces(); ++f) {
      const Vec3& a = m.cell_centroids()[static_cast<std::size_t>(m.face_owner(f))];
      const Vec3& b = m.cell_centroids()[static_cast<std::size_t>(m.face_neighbour(f))];
      worst = std::max(worst, std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2])));
    }
    return worst;
  };
  const Mesh plain = delta_wing_mesh(spec);
  spec.outer_spacing = 0.1;
  const Mesh capped = delta_wing_mesh(spec);
  EXPECT_GT(largest_step(plain), 0.2);
  EXPECT_LT(largest_step(capped), 0.1 * 1.05);
  EXPECT_GT(capped.num_cells(), plain.num_cells());
  const SurfaceMeasures a = measure(plain, {"wing"}), b = measure(capped, {"wing"});
  EXPECT_NEAR(b.wetted, a.wetted, 1e-12 * a.wetted);
  EXPECT_LT(free_stream_residual(capped), 1e-11);
  spec.outer_spacing = -1.0;
  EXPECT_NE(spec.validate().find("outer_spacing"), std::string::npos);
}

TEST(DeltaWingMesh, Delta65CroppedWithFlaps) {
  const DeltaWingSpec spec = delta65_spec();
  double seconds = 0.0;
  const Mesh mesh = timed(spec, &seconds);
  report("delta65 coarse", mesh, seconds);
  ASSERT_TRUE(has_patch(mesh, "flap_port"));
  ASSERT_TRUE(has_patch(mesh, "flap_starboard"));
  const SurfaceMeasures all = measure(mesh, {"wing", "flap_port", "flap_starboard"});
  for (int d = 0; d < 3; ++d) EXPECT_LT(std::abs(all.area_vector_sum[d]), 1e-13 * all.wetted);
  // Cropped planform 0.5 b (c + c_t); the kink is a lattice node, so only the truncated apex differs.
  const double apex_bound = truncated_apex_bound(mesh, spec);
  std::printf("  planform projection %.8f m^2, exact %.8f m^2\n", all.upper_projection, spec.planform_area());
  EXPECT_NEAR(all.upper_projection, spec.planform_area(), apex_bound);
  // Each flap: hinge and spanwise edges are lattice lines (the hinge is aft of the kink, where the local
  // semi-span is constant), so its projection is exactly chord_fraction c (outer - inner) b/2, and the
  // two flaps mirror each other.
  const double flap = spec.flaps.chord_fraction * spec.root_chord * (spec.flaps.outer - spec.flaps.inner) * spec.semi_span();
  const SurfaceMeasures port = measure(mesh, {"flap_port"}), starboard = measure(mesh, {"flap_starboard"});
  std::printf("  flap projections %.8f / %.8f m^2, exact %.8f m^2\n", port.upper_projection, starboard.upper_projection, flap);
  EXPECT_NEAR(port.upper_projection, flap, 1e-12);
  EXPECT_NEAR(starboard.upper_projection, flap, 1e-12);
  EXPECT_NEAR(port.wetted, starboard.wetted, 1e-12);
  const double fs = free_stream_residual(mesh);
  EXPECT_LT(fs, 1e-11);
}

// Medium level: twice the cells per direction (8x the cells, within the +-1-cell rounding of each
// segment's count), valid, and the wetted area converging to the analytic surface's. Disabled: building
// the 817k-cell medium grid takes 22-48 s on this shared 2-core machine (numbers in
// docs/verification/fullorder.md); run with --gtest_also_run_disabled_tests.
TEST(DeltaWingMesh, DISABLED_LevelsDoubleAndWettedAreaConverges) {
  DeltaWingSpec spec = delta80_spec("sharp");
  spec.extent = {1.0, 2.0, 1.0, 1.0};  // the far field does not change the wing surface
  double seconds = 0.0;
  const Mesh coarse = timed(spec, &seconds);
  spec.level = MeshLevel::medium;
  const Mesh medium = timed(spec, &seconds);
  report("delta80 sharp medium", medium, seconds);
  const double ratio = static_cast<double>(medium.num_cells()) / coarse.num_cells();
  std::printf("  cells coarse %d, medium %d: ratio %.2f\n", coarse.num_cells(), medium.num_cells(), ratio);
  EXPECT_GT(ratio, 7.0);
  EXPECT_LT(ratio, 9.0);
  const double exact = analytic_wetted_area(spec, 2000);
  const double ac = measure(coarse, {"wing"}).wetted, am = measure(medium, {"wing"}).wetted;
  std::printf("  wetted area: coarse %.6f, medium %.6f, analytic quadrature %.6f m^2 (errors %.2e, %.2e)\n", ac,
              am, exact, ac - exact, am - exact);
  // The polyhedral surface converges to the analytic one at first order at least (the slope jumps at the
  // bevel/flat junctions cut lattice cells: observed order ~0.9), and the medium error is below 0.5 %.
  const double order = std::log2(std::abs(ac - exact) / std::abs(am - exact));
  std::printf("  observed order of the wetted area %.2f\n", order);
  EXPECT_GT(order, 0.8);
  EXPECT_LT(std::abs(am - exact), 5e-3 * exact);
}

// Fine level (about 6.5 million cells, minutes to build here): valid, and the quality reported per level
// in docs/verification/fullorder.md.
TEST(DeltaWingMesh, DISABLED_FineLevelValid) {
  DeltaWingSpec spec = delta80_spec("sharp");
  spec.level = MeshLevel::fine;
  double seconds = 0.0;
  const Mesh mesh = timed(spec, &seconds);
  report("delta80 sharp fine", mesh, seconds);
}

}  // namespace
}  // namespace wingrock::fullorder
