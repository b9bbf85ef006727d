// Overset assembly: linear fields interpolated exactly by the least-squares stencil, the observed order of
// the max receptor error of a smooth manufactured field on refined overlapping boxes (hexahedra and
// tetrahedra, the inner box rotated and shifted), fringe layering and roles checked independently (BFS
// over faces), hole cutting around the delta80 near-body grid at several roll angles (no background field
// cell inside the analytic wing, zero orphans), the bad-input error of a component outside the background,
// the constraint and debug fields, and the conservation error of a free stream (zero).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "wingrock/fullorder/background_mesh.hpp"
#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/forces.hpp"
#include "wingrock/fullorder/overset_assembly.hpp"

namespace wingrock::fullorder {
namespace {

Mesh box(int n, const Vec3& lo, const Vec3& hi, BlockCellShape shape, const std::string& patch) {
  BlockMeshSpec spec;
  spec.ni = spec.nj = spec.nk = n;
  spec.shape = shape;
  spec.map = [lo, hi](double a, double b, double c) {
    return Vec3{lo[0] + a * (hi[0] - lo[0]), lo[1] + b * (hi[1] - lo[1]), lo[2] + c * (hi[2] - lo[2])};
  };
  spec.patch_names = {patch, patch, patch, patch, patch, patch};
  return block_mesh(spec);
}

// Background [0,1]^3 with n^3 cells; inner box of side 0.36 (finer: same n), rotated about (1, 2, 3) by
// 0.5 rad and centred at `centre`.
struct TwoBoxes {
  std::unique_ptr<CompositeMesh> composite;
  std::vector<PatchBoundary> boundaries;
};
TwoBoxes two_boxes(int n, BlockCellShape inner_shape, const Vec3& centre = {0.52, 0.47, 0.5}) {
  std::vector<ComponentMesh> parts;
  parts.push_back({"background", box(n, {0, 0, 0}, {1, 1, 1}, BlockCellShape::hexa, "farfield")});
  parts.push_back({"inner", box(n, {-0.18, -0.18, -0.18}, {0.18, 0.18, 0.18}, inner_shape, "outer")});
  TwoBoxes t;
  t.composite = std::make_unique<CompositeMesh>(std::move(parts));
  t.composite->place_component(1, RigidTransform::from_translation(centre) *
                                      RigidTransform::rotation_about_axis({0, 0, 0}, {1.0, 2.0, 3.0}, 0.5));
  t.boundaries = {{"background:farfield", BoundaryKind::farfield, {}}, {"inner:outer", BoundaryKind::overset, {}}};
  return t;
}

// Independent check of the fringe: BFS distance (in face steps) from the field cells; every receptor and
// orphan within fringe_layers of a field cell or of an overset boundary, no hole within fringe_layers of a
// field cell, no field cell within fringe_layers of an overset boundary.
struct FringeCheck {
  Index holes_too_close = 0, receptors_far = 0, field_on_overset = 0;
};
FringeCheck check_fringe(const Mesh& mesh, std::span<const CellRole> roles, const std::vector<PatchBoundary>& bcs,
                         int layers) {
  const auto nc = static_cast<std::size_t>(mesh.num_cells());
  std::vector<std::vector<Index>> nb(nc);
  for (Index f = 0; f < mesh.num_interior_faces(); ++f) {
    nb[static_cast<std::size_t>(mesh.face_owner(f))].push_back(mesh.face_neighbour(f));
    nb[static_cast<std::size_t>(mesh.face_neighbour(f))].push_back(mesh.face_owner(f));
  }
  std::vector<int> dist(nc, -1);
  std::deque<Index> queue;
  for (std::size_t c = 0; c < nc; ++c)
    if (roles[c] == CellRole::field) {
      dist[c] = 0;
      queue.push_back(static_cast<Index>(c));
    }
  while (!queue.empty()) {
    const Index c = queue.front();
    queue.pop_front();
    for (Index n : nb[static_cast<std::size_t>(c)])
      if (dist[static_cast<std::size_t>(n)] < 0) {
        dist[static_cast<std::size_t>(n)] = dist[static_cast<std::size_t>(c)] + 1;
        queue.push_back(n);
      }
  }
  // Face layers from the overset boundaries (those cells are receptors whatever their distance to field).
  std::vector<int> from_overset(nc, -1);
  for (const auto& b : bcs) {
    if (b.kind != BoundaryKind::overset) continue;
    const auto& p = mesh.patches()[mesh.patch_index(b.patch)];
    for (Index f = p.first_face; f < p.first_face + p.num_faces; ++f)
      if (from_overset[static_cast<std::size_t>(mesh.face_owner(f))] < 0) {
        from_overset[static_cast<std::size_t>(mesh.face_owner(f))] = 1;
        queue.push_back(mesh.face_owner(f));
      }
  }
  while (!queue.empty()) {
    const Index c = queue.front();
    queue.pop_front();
    for (Index n : nb[static_cast<std::size_t>(c)])
      if (from_overset[static_cast<std::size_t>(n)] < 0) {
        from_overset[static_cast<std::size_t>(n)] = from_overset[static_cast<std::size_t>(c)] + 1;
        queue.push_back(n);
      }
  }
  FringeCheck out;
  for (std::size_t c = 0; c < nc; ++c) {
    if (roles[c] == CellRole::hole && dist[c] >= 0 && dist[c] <= layers) ++out.holes_too_close;
    const bool boundary_layer = from_overset[c] >= 1 && from_overset[c] <= layers;
    if ((roles[c] == CellRole::receptor || roles[c] == CellRole::orphan) && dist[c] > layers && !boundary_layer)
      ++out.receptors_far;
    if (boundary_layer && roles[c] == CellRole::field) ++out.field_on_overset;
  }
  return out;
}

double smooth(const Vec3& x) { return std::sin(2.0 * x[0] + 0.5) * std::cos(1.5 * x[1] - 0.3) * std::exp(0.4 * x[2]); }

// Max |error| over the receptors of the smooth field interpolated from exact donor values.
double max_receptor_error(const OversetAssembly& assembly, const Mesh& mesh) {
  const auto centres = mesh.cell_centroids();
  std::vector<double> values(centres.size());
  for (std::size_t c = 0; c < centres.size(); ++c) values[c] = smooth(centres[c]);
  const auto roles = assembly.roles();
  for (std::size_t c = 0; c < centres.size(); ++c)
    if (roles[c] == CellRole::receptor) values[c] = 1e30;  // must be overwritten
  assembly.interpolate(values, 1);
  double worst = 0.0;
  for (std::size_t c = 0; c < centres.size(); ++c)
    if (roles[c] == CellRole::receptor) worst = std::max(worst, std::abs(values[c] - smooth(centres[c])));
  return worst;
}

TEST(OversetAssembly, OptionsValidate) {
  OversetOptions o;
  EXPECT_EQ(o.validate(), "");
  o.fringe_layers = 1;
  EXPECT_NE(o.validate().find("fringe_layers"), std::string::npos);
  o = {};
  o.interpolation = "cubic";
  EXPECT_NE(o.validate().find("interpolation = 'cubic'"), std::string::npos);
  o = {};
  o.min_donor_quality = 0.0;
  EXPECT_NE(o.validate().find("min_donor_quality"), std::string::npos);
  o = {};
  o.orphan_rule = "ignore";
  EXPECT_NE(o.validate().find("orphan_rule"), std::string::npos);
  auto t = two_boxes(4, BlockCellShape::hexa);
  OversetOptions bad;
  bad.donor_rules = {{"inner", {"wing"}}};
  try {
    OversetAssembly a(*t.composite, t.boundaries, bad);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("donor_rules of 'inner'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no component 'wing'"), std::string::npos) << e.what();
  }
}

// "The finer cell wins" with a resolution scale: an inner box coarser than the background (cells 1.44x
// as large per direction) loses its interior to the background; with the inner component's volumes
// counted x0.1 (< 1 / 1.44^3) it keeps everything but its forced outer fringe, and no background cell
// whose centre is inside the inner box beyond that fringe stays a field cell.
TEST(OversetAssembly, ResolutionScaleLetsACoarserNearBodyGridKeepItsRegion) {
  const int n = 20;
  std::vector<ComponentMesh> parts;
  parts.push_back({"background", box(n, {0, 0, 0}, {1, 1, 1}, BlockCellShape::hexa, "farfield")});
  parts.push_back({"inner", box(n / 4, {-0.18, -0.18, -0.18}, {0.18, 0.18, 0.18}, BlockCellShape::hexa, "outer")});
  CompositeMesh composite(std::move(parts));
  composite.place_component(1, RigidTransform::from_translation({0.52, 0.47, 0.5}) *
                                   RigidTransform::rotation_about_axis({0, 0, 0}, {1.0, 2.0, 3.0}, 0.5));
  const std::vector<PatchBoundary> bcs = {{"background:farfield", BoundaryKind::farfield, {}},
                                          {"inner:outer", BoundaryKind::overset, {}}};
  auto count = [&](const OversetAssembly& a) {
    const auto roles = a.roles();
    const auto comp = composite.cell_components();
    const auto centres = composite.mesh().cell_centroids();
    const RigidTransform to_inner = composite.placements()[1].inverse();
    int inner_field = 0, background_field_inside = 0;
    for (std::size_t c = 0; c < roles.size(); ++c) {
      if (roles[c] != CellRole::field) continue;
      if (comp[c] == 1) ++inner_field;
      const Vec3 x = to_inner.apply(centres[c]);
      // inside the inner box beyond its 2-layer forced fringe (inner cells 0.072 wide)
      if (comp[c] == 0 && std::abs(x[0]) < 0.18 - 2 * 0.072 && std::abs(x[1]) < 0.18 - 2 * 0.072 && std::abs(x[2]) < 0.18 - 2 * 0.072)
        ++background_field_inside;
    }
    return std::pair{inner_field, background_field_inside};
  };
  OversetAssembly plain(composite, bcs);
  plain.assemble();
  const auto [plain_inner, plain_inside] = count(plain);
  EXPECT_EQ(plain_inner, 0);  // every inner cell is coarser than the background cell it lies in
  EXPECT_GT(plain_inside, 0);
  OversetOptions o;
  o.resolution_scales = {{"inner", 0.1}};
  OversetAssembly scaled(composite, bcs, o);
  scaled.assemble();
  const auto [scaled_inner, scaled_inside] = count(scaled);
  EXPECT_EQ(scaled_inner, 1);  // 5^3 cells, all but the centre one within the 2 forced layers
  EXPECT_EQ(scaled_inside, 0);
  EXPECT_EQ(scaled.statistics().orphan_cells, 0);
  o.resolution_scales = {{"inner", 0.0}};
  EXPECT_NE(o.validate().find("resolution scale of component 'inner'"), std::string::npos) << o.validate();
  o.resolution_scales = {{"wing", 0.1}};
  EXPECT_THROW(OversetAssembly(composite, bcs, o), std::invalid_argument);
}

TEST(OversetAssembly, LinearFieldsExact) {
  for (BlockCellShape shape : {BlockCellShape::hexa, BlockCellShape::tetra}) {
    auto t = two_boxes(24, shape);
    OversetAssembly assembly(*t.composite, t.boundaries);
    assembly.assemble();
    const auto& s = assembly.statistics();
    std::printf("shape %d: field %d receptor %d hole %d orphan %d uncovered %d min quality %.3f\n", static_cast<int>(shape),
                s.field_cells, s.receptor_cells, s.hole_cells, s.orphan_cells, s.uncovered_cells, s.min_donor_quality);
    EXPECT_EQ(s.orphan_cells, 0);
    EXPECT_GT(s.receptor_cells, 0);
    EXPECT_GT(s.hole_cells, 0);
    EXPECT_EQ(s.low_quality_stencils, 0);
    const Mesh& mesh = t.composite->mesh();
    const auto centres = mesh.cell_centroids();
    auto exact = [](const Vec3& x) {
      return FlowVector{1.0 + 0.1 * x[0] + 0.2 * x[1] - 0.1 * x[2], 0.3 - 0.2 * x[0] + 0.1 * x[2], 0.1 * x[1],
                        -0.05 + 0.3 * x[0] - 0.2 * x[1], 5.0 + x[0] - 2.0 * x[1] + 0.5 * x[2]};
    };
    std::vector<FlowVector> u(centres.size());
    for (std::size_t c = 0; c < u.size(); ++c) u[c] = exact(centres[c]);
    const auto roles = assembly.roles();
    for (std::size_t c = 0; c < u.size(); ++c)
      if (roles[c] == CellRole::receptor) u[c] = {1.0, 0.0, 0.0, 0.0, 2.5};
    assembly.interpolate(u);
    double worst = 0.0;
    for (std::size_t c = 0; c < u.size(); ++c) {
      const FlowVector e = exact(centres[c]);
      for (int v = 0; v < kFlowVariables; ++v) worst = std::max(worst, std::abs(u[c][v] - e[v]));
    }
    EXPECT_LT(worst, 1e-12) << "shape " << static_cast<int>(shape);  // linear fields: exact to round-off
    // The stencil weights are the data: sum to one (constant fields exact) to round-off.
    const auto& st = assembly.stencils();
    for (std::size_t k = 0; k < st.receptors.size(); ++k) {
      double sum = 0.0;
      for (Index j = st.offsets[k]; j < st.offsets[k + 1]; ++j) sum += st.weights[static_cast<std::size_t>(j)];
      EXPECT_NEAR(sum, 1.0, 1e-12);
      EXPECT_NE(t.composite->component_of_cell(st.receptors[k]), st.donor_component[k]);
      for (Index j = st.offsets[k]; j < st.offsets[k + 1]; ++j)
        EXPECT_EQ(roles[static_cast<std::size_t>(st.donor_cells[static_cast<std::size_t>(j)])], CellRole::field);
    }
    const FringeCheck f = check_fringe(mesh, roles, t.boundaries, 2);
    EXPECT_EQ(f.holes_too_close, 0);
    EXPECT_EQ(f.receptors_far, 0);
    EXPECT_EQ(f.field_on_overset, 0);
    // Constraint: fixed = not field; apply() sets receptors and leaves field cells and holes alone.
    const CellConstraint constraint = assembly.constraint();
    ASSERT_EQ(constraint.fixed.size(), u.size());
    std::vector<FlowVector> v(u.size());
    for (std::size_t c = 0; c < v.size(); ++c) {
      EXPECT_EQ(constraint.fixed[c], roles[c] == CellRole::field ? 0 : 1);
      v[c] = roles[c] == CellRole::receptor ? FlowVector{1.0, 0.0, 0.0, 0.0, 2.5} : u[c];
    }
    std::vector<double> turbulence(u.size(), 0.0);
    for (std::size_t c = 0; c < u.size(); ++c) turbulence[c] = roles[c] == CellRole::receptor ? -1.0 : 2.0 + centres[c][1];
    constraint.apply(v, turbulence);
    for (std::size_t c = 0; c < v.size(); ++c) {
      for (int k = 0; k < kFlowVariables; ++k) EXPECT_NEAR(v[c][k], u[c][k], 1e-12);
      EXPECT_NEAR(turbulence[c], 2.0 + centres[c][1], 1e-12);
    }
    // Debug fields: one value per cell, roles as numbers.
    const auto fields = assembly.debug_fields();
    ASSERT_EQ(fields.size(), 5u);
    EXPECT_EQ(fields[0].name, "OversetRole");
    for (const auto& field : fields) ASSERT_EQ(field.values.size(), u.size());
    for (std::size_t c = 0; c < u.size(); ++c) EXPECT_EQ(fields[0].values[c], static_cast<double>(static_cast<int>(roles[c])));
  }
}

// Acceptance (issue 5): order >= 1.9 of the max receptor error of a smooth field on refined overlapping
// grids. Levels n = 10, 20, 40 (hexahedra) and 8, 16, 32 (tetrahedral inner box), both components refined
// together, the inner box rotated and shifted. The reference is the exact field at the receptor centres.
void check_order(BlockCellShape shape, const std::vector<int>& levels, const OversetOptions& options, double order_min,
                 double pairwise_min) {
  {
    std::vector<double> errors;
    for (int n : levels) {
      auto t = two_boxes(n, shape);
      OversetAssembly assembly(*t.composite, t.boundaries, options);
      assembly.assemble();
      EXPECT_EQ(assembly.statistics().orphan_cells, 0);
      errors.push_back(max_receptor_error(assembly, t.composite->mesh()));
      std::printf("shape %d n %d cells %d receptors %d max error %.3e assembly %.3f s\n", static_cast<int>(shape), n,
                  t.composite->mesh().num_cells(), assembly.statistics().receptor_cells, errors.back(),
                  assembly.statistics().assembly_seconds);
    }
    // Observed order: the least-squares slope of log(error) against log(n) over the levels (the max over
    // receptors samples the donor-relative positions quasi-randomly, so pairwise ratios scatter by ~0.1).
    double mx = 0.0, my = 0.0;
    for (std::size_t i = 0; i < errors.size(); ++i) {
      mx += std::log(static_cast<double>(levels[i])) / static_cast<double>(errors.size());
      my += std::log(errors[i]) / static_cast<double>(errors.size());
    }
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < errors.size(); ++i) {
      const double dx = std::log(static_cast<double>(levels[i])) - mx;
      sxy += dx * (std::log(errors[i]) - my);
      sxx += dx * dx;
    }
    const double order = -sxy / sxx;
    for (std::size_t i = 1; i < errors.size(); ++i) {
      const double pairwise = std::log(errors[i - 1] / errors[i]) / std::log(2.0);
      std::printf("shape %d pairwise order %.3f\n", static_cast<int>(shape), pairwise);
      EXPECT_GE(pairwise, pairwise_min);  // each refinement clearly of the order
    }
    std::printf("shape %d observed order (fit over %zu levels) %.3f\n", static_cast<int>(shape), levels.size(), order);
    EXPECT_GE(order, order_min);
  }
}

// Acceptance (issue 5): second order of the max receptor error, each refinement >= 1.75.
void check_second_order(BlockCellShape shape, const std::vector<int>& levels) {
  check_order(shape, levels, OversetOptions{}, 1.9, 1.75);
}

TEST(OversetAssembly, SecondOrderInterpolationHexahedra) { check_second_order(BlockCellShape::hexa, {10, 20, 40}); }
TEST(OversetAssembly, SecondOrderInterpolationTetrahedra) { check_second_order(BlockCellShape::tetra, {8, 16, 32}); }

// quadratic_least_squares: quadratic fields are interpolated exactly (reference: the field at the receptor
// centres; tolerance 1e-10 of its scale, round-off of the 10x10 normal equations) wherever the quadratic
// stencil is used, which on these boxes is every receptor.
TEST(OversetAssembly, QuadraticStencilsAreExactForQuadraticFields) {
  OversetOptions options;
  options.interpolation = "quadratic_least_squares";
  auto t = two_boxes(16, BlockCellShape::hexa);
  OversetAssembly assembly(*t.composite, t.boundaries, options);
  assembly.assemble();
  const auto& s = assembly.statistics();
  EXPECT_EQ(s.orphan_cells, 0);
  EXPECT_EQ(s.quadratic_stencils, s.receptor_cells);
  EXPECT_EQ(s.low_quality_stencils, 0);
  const auto centres = t.composite->mesh().cell_centroids();
  auto field = [](const Vec3& x) {
    return 2.0 + 0.3 * x[0] - 0.7 * x[1] + 0.2 * x[2] + 1.5 * x[0] * x[0] - 0.8 * x[1] * x[1] + 0.6 * x[2] * x[2] +
           0.9 * x[0] * x[1] - 0.4 * x[1] * x[2] + 0.5 * x[0] * x[2];
  };
  std::vector<double> values(centres.size());
  for (std::size_t c = 0; c < values.size(); ++c) values[c] = field(centres[c]);
  const auto roles = assembly.roles();
  for (std::size_t c = 0; c < values.size(); ++c)
    if (roles[c] == CellRole::receptor) values[c] = 1e30;
  assembly.interpolate(values, 1);
  double worst = 0.0;
  for (std::size_t c = 0; c < values.size(); ++c)
    if (roles[c] == CellRole::receptor) worst = std::max(worst, std::abs(values[c] - field(centres[c])));
  EXPECT_LT(worst, 1e-10);
  // The linear stencil is not: its error on the same field is O(h^2), far above round-off.
  OversetAssembly linear(*t.composite, t.boundaries);
  linear.assemble();
  for (std::size_t c = 0; c < values.size(); ++c) values[c] = linear.roles()[c] == CellRole::receptor ? 1e30 : field(centres[c]);
  linear.interpolate(values, 1);
  double linear_worst = 0.0;
  for (std::size_t c = 0; c < values.size(); ++c)
    if (linear.roles()[c] == CellRole::receptor) linear_worst = std::max(linear_worst, std::abs(values[c] - field(centres[c])));
  EXPECT_GT(linear_worst, 1e-5);
}

// quadratic_least_squares: third order (O(h^3) for an exact-for-quadratics fit) of the max receptor error
// of the smooth field on hexahedra, n = 10, 20, 40. MEASURED: pairwise 2.78 and 2.67, fitted 2.73 (the
// linear stencil on the same grids: 1.92); the max over receptors on three levels is not yet asymptotic, so
// the bounds are 2.6 fitted and 2.5 per refinement: well above what any second-order stencil gives.
TEST(OversetAssembly, ThirdOrderInterpolationWithQuadraticStencils) {
  OversetOptions options;
  options.interpolation = "quadratic_least_squares";
  check_order(BlockCellShape::hexa, {10, 20, 40}, options, 2.6, 2.5);
}

TEST(OversetAssembly, ComponentOutsideBackgroundIsAnError) {
  auto t = two_boxes(8, BlockCellShape::hexa, {0.95, 0.5, 0.5});
  OversetAssembly assembly(*t.composite, t.boundaries);
  try {
    assembly.assemble();
    ADD_FAILURE() << "no error";
  } catch (const OversetError& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_NE(what.find("a component lies (partly) outside the background: component 'inner' cell "), std::string::npos) << what;
    EXPECT_NE(what.find("has no donor and is not inside any other component"), std::string::npos) << what;
  }
}

// Orphans: inner box 'a' may take donors only from inner box 'b', which is barely larger, so a's outer
// fringe lies in b's own outer fringe (forced receptors, not valid donors). Those receptors are orphans:
// counted, located (cell, component, centre), given the nearest field cell of 'b', never silent; with
// orphan_rule = "error" the assembly throws naming the component and cell.
TEST(OversetAssembly, OrphansCountedLocatedAndHandled) {
  std::vector<ComponentMesh> parts;
  parts.push_back({"background", box(12, {0, 0, 0}, {1, 1, 1}, BlockCellShape::hexa, "farfield")});
  parts.push_back({"a", box(16, {0.32, 0.32, 0.32}, {0.68, 0.68, 0.68}, BlockCellShape::hexa, "outer")});
  parts.push_back({"b", box(16, {0.31, 0.31, 0.31}, {0.69, 0.69, 0.69}, BlockCellShape::hexa, "outer")});
  CompositeMesh composite(std::move(parts));
  const std::vector<PatchBoundary> bcs{{"background:farfield", BoundaryKind::farfield, {}},
                                       {"a:outer", BoundaryKind::overset, {}},
                                       {"b:outer", BoundaryKind::overset, {}}};
  OversetOptions options;
  options.donor_rules = {{"a", {"b"}}, {"b", {"background"}}};
  OversetAssembly assembly(composite, bcs, options);
  assembly.assemble();
  const auto& s = assembly.statistics();
  std::printf("orphans %d (receptors %d)\n", s.orphan_cells, s.receptor_cells);
  ASSERT_GT(s.orphan_cells, 0);
  ASSERT_EQ(s.orphans.size(), static_cast<std::size_t>(s.orphan_cells));
  const auto roles = assembly.roles();
  const auto& st = assembly.stencils();
  for (const OrphanLocation& o : s.orphans) {
    EXPECT_EQ(o.component, "a");
    EXPECT_EQ(roles[static_cast<std::size_t>(o.cell)], CellRole::orphan);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(o.centroid[d], composite.mesh().cell_centroids()[static_cast<std::size_t>(o.cell)][d]);
  }
  for (std::size_t k = 0; k < st.receptors.size(); ++k) {
    if (roles[static_cast<std::size_t>(st.receptors[k])] != CellRole::orphan) continue;
    ASSERT_EQ(st.offsets[k + 1] - st.offsets[k], 1);  // the nearest valid donor alone
    const Index d = st.donor_cells[static_cast<std::size_t>(st.offsets[k])];
    EXPECT_EQ(composite.component_of_cell(d), 2u);
    EXPECT_EQ(roles[static_cast<std::size_t>(d)], CellRole::field);
  }
  // Orphans are fixed cells of the constraint and appear in the debug role field as 3.
  const CellConstraint c = assembly.constraint();
  EXPECT_EQ(c.fixed[static_cast<std::size_t>(s.orphans[0].cell)], 1);
  EXPECT_EQ(assembly.debug_fields()[0].values[static_cast<std::size_t>(s.orphans[0].cell)], 3.0);
  options.orphan_rule = "error";
  OversetAssembly strict(composite, bcs, options);
  try {
    strict.assemble();
    ADD_FAILURE() << "no error";
  } catch (const OversetError& e) {
    EXPECT_NE(std::string(e.what()).find("orphan receptor: component 'a' cell "), std::string::npos) << e.what();
  }
}

TEST(OversetAssembly, FreeStreamConservationErrorIsZero) {
  auto t = two_boxes(8, BlockCellShape::hexa);
  OversetAssembly assembly(*t.composite, t.boundaries);
  assembly.assemble();
  const Gas gas;
  const FlowVector w{1.2, 30.0, 5.0, -3.0, 1.0e5};
  FlowResidual residual(t.composite->mesh(), gas, w, t.boundaries, SpatialOptions{});
  std::vector<FlowVector> u(static_cast<std::size_t>(t.composite->mesh().num_cells()), conservative_from_primitive(w, gas.gamma));
  std::vector<FlowVector> r(u.size());
  residual.evaluate(u, r);
  const ConservationError e = overset_conservation_error(residual, r, assembly.roles(), 1.0);
  for (int v = 0; v < kFlowVariables; ++v) EXPECT_LT(std::abs(e.relative[v]), 1e-12);  // uniform flow: round-off
  // A non-uniform state: the error is the net flux through the field region's faces with non-field cells,
  // which the same sum over those interior faces reproduces (independent bookkeeping).
  for (std::size_t c = 0; c < u.size(); ++c) {
    const Vec3& x = t.composite->mesh().cell_centroids()[c];
    u[c] = conservative_from_primitive({1.2 + 0.1 * x[0], 30.0 + 5.0 * x[1], 5.0, -3.0, 1.0e5 * (1.0 + 0.01 * x[2])}, gas.gamma);
  }
  residual.evaluate(u, r);
  const ConservationError e2 = overset_conservation_error(residual, r, assembly.roles(), 1.0);
  const auto roles = assembly.roles();
  const Mesh& m = t.composite->mesh();
  double interface_mass = 0.0;
  for (Index f = 0; f < m.num_interior_faces(); ++f) {
    const bool fo = roles[static_cast<std::size_t>(m.face_owner(f))] == CellRole::field;
    const bool fn = roles[static_cast<std::size_t>(m.face_neighbour(f))] == CellRole::field;
    if (fo != fn) interface_mass += (fo ? 1.0 : -1.0) * residual.face_fluxes()[static_cast<std::size_t>(f)][0];
  }
  EXPECT_NEAR(e2.mass(), interface_mass / (1.2 * std::sqrt(30.0 * 30.0 + 25.0 + 9.0)), 1e-12);
  EXPECT_GT(std::abs(e2.mass()), 1e-6);  // the check is not vacuous
}

// The delta80 near-body grid (sharp edges, coarse, small outer extent) in a Cartesian background, rolled
// about its body x axis: no background field cell inside the wing (analytic geometry), all fringe layers,
// zero orphans at every roll angle.
TEST(OversetAssembly, Delta80HoleCuttingAtRollAngles) {
  DeltaWingSpec spec = delta80_spec("sharp");
  spec.extent = {0.4, 0.8, 0.45, 0.45};  // root chords
  BackgroundMeshSpec bg;
  bg.lower = {-1.5, -1.5, -1.5};
  bg.upper = {3.5, 1.5, 1.5};
  bg.box_lower = {-0.7, -0.8, -0.825};  // 32 cells of 0.05 m in z: a layer of centres on the mid-plane z = 0
  bg.box_upper = {2.2, 0.8, 0.775};
  bg.box_spacing = 0.05;
  bg.stretching = 1.3;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ComponentMesh> parts;
  parts.push_back({"background", background_mesh(bg)});
  parts.push_back({"wing", delta_wing_mesh(spec)});
  CompositeMesh composite(std::move(parts));
  std::vector<PatchBoundary> bcs{{"background:farfield", BoundaryKind::farfield, {}},
                                 {"wing:wing", BoundaryKind::slip_wall, {}},
                                 {"wing:farfield", BoundaryKind::overset, {}}};
  OversetAssembly assembly(composite, bcs);
  std::printf("meshes + trees: %.2f s, %d cells (wing %d)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), composite.mesh().num_cells(),
              composite.components()[1].num_cells);
  const auto& wing = composite.components()[1];
  const auto& background = composite.components()[0];
  Index total_inside = 0;
  for (double angle_deg : {0.0, 5.0, 10.0, 20.0, 45.0}) {
    composite.place_component(1, RigidTransform::rotation_about_axis({0, 0, 0}, {1, 0, 0}, angle_deg * std::numbers::pi / 180.0));
    assembly.assemble();
    const auto& s = assembly.statistics();
    std::printf("roll %4.0f deg: field %d receptor %d hole %d orphan %d uncovered %d defects %d min quality %.3f, %.3f s\n",
                angle_deg, s.field_cells, s.receptor_cells, s.hole_cells, s.orphan_cells, s.uncovered_cells,
                s.fringe_defects, s.min_donor_quality, s.assembly_seconds);
    EXPECT_EQ(s.orphan_cells, 0) << angle_deg;  // acceptance: zero orphans
    EXPECT_EQ(s.fringe_defects, 0) << angle_deg;
    const auto roles = assembly.roles();
    const FringeCheck f = check_fringe(composite.mesh(), roles, bcs, 2);
    EXPECT_EQ(f.holes_too_close, 0) << angle_deg;
    EXPECT_EQ(f.receptors_far, 0) << angle_deg;
    EXPECT_EQ(f.field_on_overset, 0) << angle_deg;
    // Background cells whose centre is inside the analytic wing (in the wing's frame) are holes.
    const RigidTransform to_wing = composite.placements()[1].inverse();
    Index inside = 0, inside_not_hole = 0;
    for (Index c = background.first_cell; c < background.first_cell + background.num_cells; ++c) {
      const Vec3 x = to_wing.apply(composite.mesh().cell_centroids()[static_cast<std::size_t>(c)]);
      if (x[0] <= 0.0 || x[0] >= spec.root_chord) continue;
      if (std::abs(x[1]) >= spec.semi_span() * x[0] / spec.root_chord) continue;
      if (std::abs(x[2]) >= delta_wing_half_thickness(spec, x[0], x[1])) continue;
      ++inside;
      if (roles[static_cast<std::size_t>(c)] != CellRole::hole) ++inside_not_hole;
    }
    EXPECT_EQ(inside_not_hole, 0) << angle_deg;
    total_inside += inside;
    // The wing's field cells next to its wall stay field (the near-body grid resolves the wall).
    Index wall_not_field = 0;
    const auto& wp = composite.mesh().patches()[composite.patch_index("wing", "wing")];
    for (Index fc = wp.first_face; fc < wp.first_face + wp.num_faces; ++fc)
      if (roles[static_cast<std::size_t>(composite.mesh().face_owner(fc))] != CellRole::field) ++wall_not_field;
    EXPECT_EQ(wall_not_field, 0) << angle_deg;
    std::printf("  background centres inside the wing: %d (all holes)\n", inside);
    (void)wing;
  }
  EXPECT_GT(total_inside, 0);  // the explicit cut was exercised
}


// Study (disabled: tens of minutes): the same steady Euler case solved on one grid and overset. The
// delta80 sharp wing (coarse lattice, 102 112 cells) at M = 0.2, alpha = 20 deg, Roe, first order then
// second order (40 first-order iterations, then OVERSET_STUDY_ITERATIONS), plain Roe, Newton-Krylov:
//   single   the near-body lattice with the default far field (5 c upstream, 8 c downstream, 5 c around);
//   overset  the same lattice with a small far field (1 c around, 4 c downstream; BoundaryKind::overset)
//            inside a Cartesian background reaching the same far-field box (0.15 m cells around the near-body grid).
// Run: OVERSET_STUDY_GRID=single|overset [OVERSET_STUDY_ITERATIONS=100] [OVERSET_STUDY_OUT=dir]
//      build/tests/fullorder_overset_assembly_test --gtest_also_run_disabled_tests --gtest_filter=*EulerOverset*
// Prints CL, CD, Cm (about x = 0.6 c) every 10 iterations and writes dir/<grid>.txt; the two runs are compared
// in docs/verification/overset.md (acceptance: forces within 0.5 %). The converged comparison that shows the
// acceptance is the bump channel of overset_single_grid_test.cpp (docs/verification/overset-acceptance.md).
TEST(OversetAssembly, DISABLED_Delta80EulerOversetVsSingleGrid) {
  const char* grid_env = std::getenv("OVERSET_STUDY_GRID");
  const std::string grid = grid_env ? grid_env : "overset";
  const char* it_env = std::getenv("OVERSET_STUDY_ITERATIONS");
  const int iterations = it_env ? std::atoi(it_env) : 100;
  const char* out_env = std::getenv("OVERSET_STUDY_OUT");
  const std::filesystem::path out = out_env ? out_env : std::string(WINGROCK_BINARY_DIR) + "/overset_study";
  std::filesystem::create_directories(out);
  const auto t0 = std::chrono::steady_clock::now();
  DeltaWingSpec spec = delta80_spec("sharp");
  std::vector<ComponentMesh> parts;
  std::vector<PatchBoundary> bcs;
  if (grid == "single") {
    parts.push_back({"wing", delta_wing_mesh(spec)});
    bcs = {{"wing:wing", BoundaryKind::slip_wall, {}}, {"wing:farfield", BoundaryKind::farfield, {}}};
  } else {
    const double c = spec.root_chord;
    BackgroundMeshSpec bg;
    bg.lower = {-5.0 * c, -5.0 * c, -5.0 * c};
    bg.upper = {9.0 * c, 5.0 * c, 5.0 * c};
    bg.box_lower = {-1.15 * c, -1.15 * c, -1.15 * c};
    bg.box_upper = {5.1 * c, 1.15 * c, 1.15 * c};
    bg.box_spacing = 0.15;
    bg.stretching = 1.3;
    parts.push_back({"background", background_mesh(bg)});
    spec.extent = {1.0, 4.0, 1.0, 1.0};
    parts.push_back({"wing", delta_wing_mesh(spec)});
    bcs = {{"background:farfield", BoundaryKind::farfield, {}}, {"wing:wing", BoundaryKind::slip_wall, {}},
           {"wing:farfield", BoundaryKind::overset, {}}};
  }
  CompositeMesh composite(std::move(parts));
  const Mesh& mesh = composite.mesh();
  std::unique_ptr<OversetAssembly> assembly;
  if (composite.num_components() > 1) {
    assembly = std::make_unique<OversetAssembly>(composite, bcs);
    assembly->assemble();
    const auto& st = assembly->statistics();
    std::printf("overset: field %d receptor %d hole %d orphan %d, min quality %.3f, assembly %.3f s\n", st.field_cells,
                st.receptor_cells, st.hole_cells, st.orphan_cells, st.min_donor_quality, st.assembly_seconds);
    ASSERT_EQ(st.orphan_cells, 0);
    write_cgns_solution(out / "overset_roles.cgns", mesh, assembly->debug_fields(), {}, {}, "");
  }
  std::printf("%s: %d cells\n", grid.c_str(), mesh.num_cells());
  const Gas gas;
  const double alpha = 20.0 * std::numbers::pi / 180.0;
  const double rho = 1.225, p = 101325.0, speed = 0.2 * std::sqrt(gas.gamma * p / rho);
  const FlowVector w_inf{rho, speed * std::cos(alpha), 0.0, speed * std::sin(alpha), p};
  std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), conservative_from_primitive(w_inf, gas.gamma));
  ForceReference ref;
  ref.area = spec.planform_area();
  ref.span = spec.span;
  ref.chord = spec.root_chord;
  ref.moment_center = {0.6 * spec.root_chord, 0.0, 0.0};
  ref.alpha = alpha;
  const std::vector<std::size_t> wall{composite.patch_index("wing", "wing")};
  ForceReport forces;
  double conservation = 0.0;
  std::ofstream log(out / (grid + ".txt"));
  for (int stage = 0; stage < 2; ++stage) {
    SpatialOptions options;
    options.order = stage == 0 ? 1 : 2;
    options.flux_options.low_mach = false;  // plain Roe, as the single-grid delta80 study (LM-Roe fails there)
    FlowResidual residual(mesh, gas, w_inf, bcs, options);
    PseudoTimeOptions pto;
    pto.cfl_start = stage == 0 ? 2.0 : 20.0;
    pto.cfl_max = stage == 0 ? 200.0 : 2000.0;
    pto.cfl_growth = 1.3;
    pto.max_iterations = stage == 0 ? 40 : iterations;
    pto.residual_drop_orders = stage == 0 ? 3.0 : 6.0;
    pto.gmres_restart = 25;
    pto.gmres_max_iterations = 25;
    PseudoTimeSolver solver(residual, pto);
    if (assembly) solver.set_constraint(assembly->constraint());
    std::vector<FlowVector> r(u.size());
    const PseudoTimeResult result = solver.solve(u, [&](const IterationReport& rep) {
      if (rep.iteration % 10 == 0) {
        residual.evaluate(u, r);
        forces = integrate_forces(residual, wall, ref);
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        char line[256];
        std::snprintf(line, sizeof line, "order %d it %4d res %.3e drop %.2f cfl %.3g CL %.5f CD %.5f Cm %.5f %.0f s\n",
                      stage + 1, rep.iteration, rep.residual, rep.drop_orders, rep.cfl, forces.CL, forces.CD, forces.Cm,
                      elapsed);
        std::printf("%s", line);
        std::fflush(stdout);
        log << line;
        log.flush();
      }
      return true;
    });
    residual.evaluate(u, r);
    forces = integrate_forces(residual, wall, ref);
    if (assembly) conservation = overset_conservation_error(residual, r, assembly->roles(), ref.area).mass();
    char line[256];
    std::snprintf(line, sizeof line, "stage %d: %d iterations, drop %.2f (%s)\n", stage + 1, result.iterations,
                  result.drop_orders, result.stop_reason.c_str());
    std::printf("%s", line);
    log << line;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char line[512];
  std::snprintf(line, sizeof line, "%s final: cells %d CL %.5f CD %.5f Cm %.5f Cl %.3e mass conservation error %.3e wall %.0f s\n",
                grid.c_str(), mesh.num_cells(), forces.CL, forces.CD, forces.Cm, forces.Cl, conservation, seconds);
  std::printf("%s", line);
  log << line;
}

}  // namespace
}  // namespace wingrock::fullorder
