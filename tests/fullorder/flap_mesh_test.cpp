// Flap component grids (flap_mesh.hpp) and the cut-out wing grid (FlapSpec::cut_out): the flap grid is
// valid (positive volumes, closed cells), its wall area is the exact wetted area of the flap and its outer
// boundary the exact box; the flap rotates about the hinge line exactly (nodes vs an explicit rotation
// through the motion tree background -> wing -> flap); the cut-out wing grid has no wall in the notch; and
// the overset assembly of background + wing (cut out) + both flaps at eta = -5, 0, +5 deg and over a
// cycle of 12 positions of wing roll and flap deflection has zero orphans, no fringe defects, two fringe
// layers (checked independently by BFS), every wing cell inside the analytic deflected flap a hole, and
// the cells next to each wall field cells.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <numbers>

#include <gtest/gtest.h>

#include "wingrock/fullorder/background_mesh.hpp"
#include "wingrock/fullorder/composite_mesh.hpp"
#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/flap_mesh.hpp"
#include "wingrock/fullorder/motion_tree.hpp"
#include "wingrock/fullorder/overset_assembly.hpp"

namespace wingrock::fullorder {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

double patch_area(const Mesh& m, const std::string& name, Vec3* sum = nullptr) {
  const auto& p = m.patches()[m.patch_index(name)];
  double area = 0.0;
  Vec3 s{0, 0, 0};
  for (Index f = p.first_face; f < p.first_face + p.num_faces; ++f) {
    const Vec3& a = m.face_area_vectors()[static_cast<std::size_t>(f)];
    area += norm(a);
    for (int d = 0; d < 3; ++d) s[static_cast<std::size_t>(d)] += a[static_cast<std::size_t>(d)];
  }
  if (sum) *sum = s;
  return area;
}

DeltaWingSpec cut_out_wing() {
  DeltaWingSpec w = delta65_spec();
  w.flaps.cut_out = true;
  w.extent = {1.0, 4.0, 1.0, 1.0};  // the near-body block of the delta65 examples
  return w;
}

TEST(FlapMesh, ValidClosedCellsAndExactAreas) {
  FlapMeshSpec spec;
  spec.wing = cut_out_wing();
  const Mesh m = flap_mesh(spec);
  std::printf("flap grid: %d cells, %d nodes\n", m.num_cells(), m.num_nodes());
  ASSERT_GT(m.num_cells(), 1000);
  // No inverted cell (MeshBuilder also refuses them) and every cell closed: sum of its outward area vectors
  // = 0 to round-off (relative to the cell's face areas).
  std::vector<Vec3> closure(static_cast<std::size_t>(m.num_cells()), Vec3{0, 0, 0});
  std::vector<double> face_sum(static_cast<std::size_t>(m.num_cells()), 0.0);
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Vec3& a = m.face_area_vectors()[static_cast<std::size_t>(f)];
    const auto o = static_cast<std::size_t>(m.face_owner(f));
    for (int d = 0; d < 3; ++d) closure[o][static_cast<std::size_t>(d)] += a[static_cast<std::size_t>(d)];
    face_sum[o] += norm(a);
    if (const Index n = m.face_neighbour(f); n >= 0) {
      for (int d = 0; d < 3; ++d) closure[static_cast<std::size_t>(n)][static_cast<std::size_t>(d)] -= a[static_cast<std::size_t>(d)];
      face_sum[static_cast<std::size_t>(n)] += norm(a);
    }
  }
  double worst = 0.0, min_volume = 1e300;
  for (Index c = 0; c < m.num_cells(); ++c) {
    worst = std::max(worst, norm(closure[static_cast<std::size_t>(c)]) / face_sum[static_cast<std::size_t>(c)]);
    min_volume = std::min(min_volume, m.cell_volumes()[static_cast<std::size_t>(c)]);
  }
  EXPECT_LT(worst, 1e-13);  // round-off of the face triangulation
  EXPECT_GT(min_volume, 0.0);
  // Wall: the flap's faces are planar pieces of the exact surface (nodes on the bevel start and on both
  // ends of every planar piece), so the area is the exact wetted area to round-off; closed surface.
  Vec3 wall_sum{};
  const double wall = patch_area(m, "flap", &wall_sum);
  const double exact = flap_wetted_area(spec.wing);
  std::printf("flap wall area %.12e m^2, exact %.12e m^2\n", wall, exact);
  EXPECT_NEAR(wall / exact, 1.0, 1e-12);
  EXPECT_LT(norm(wall_sum) / wall, 1e-13);
  // Independent value of the exact area for the delta65 preset: plate of 10 mm (h0 = 5 mm), bevel 20 deg
  // ending in a 0.4 mm flat, chord 0.12 * 0.482 m, span (0.95 - 0.35) * 0.191 m.
  {
    const double L = 0.12 * 0.482, b = 0.6 * 0.191, h0 = 0.005, e = 0.0002, t = std::tan(20.0 * kDeg);
    const double lb = (h0 - e) / t;  // bevel length along x
    const double area = 2.0 * b * ((L - lb) + lb / std::cos(20.0 * kDeg)) + b * 2.0 * (h0 + e) +
                        2.0 * (2.0 * h0 * (L - lb) + (h0 + e) * lb);
    EXPECT_NEAR(exact / area, 1.0, 1e-14);
  }
  // Outer boundary: the box, exact.
  const FlapSpec& fl = spec.wing.flaps;
  const double s = spec.wing.semi_span(), L = fl.chord_fraction * spec.wing.root_chord;
  const double dx = (fl.hinge_gap - spec.gap_margin) + L + spec.downstream;
  const double dy = (fl.outer - fl.inner) * s + 2.0 * (fl.side_gap - spec.gap_margin);
  const double dz = 2.0 * spec.vertical;
  EXPECT_NEAR(patch_area(m, "overset") / (2.0 * (dx * dy + dy * dz + dx * dz)), 1.0, 1e-12);
  // Bad input names the option.
  FlapMeshSpec bad = spec;
  bad.gap_margin = 0.0002;
  EXPECT_NE(bad.validate().find("gap_margin"), std::string::npos) << bad.validate();
  bad = spec;
  bad.wing.flaps.enabled = false;
  EXPECT_NE(bad.validate().find("flaps.enabled"), std::string::npos) << bad.validate();
  EXPECT_THROW(parse_flap_side("left"), MeshError);
}

// The flap grids in the wing frame, rotated by the motion tree about the hinge line: every node where an
// explicit rotation about the line (x_h, ., 0) || y puts it (not Rodrigues: cos/sin written out).
TEST(FlapMesh, RotatesAboutTheHingeLineExactly) {
  const DeltaWingSpec wing = cut_out_wing();
  const double xh = (1.0 - wing.flaps.chord_fraction) * wing.root_chord, s = wing.semi_span();
  const double L = wing.flaps.chord_fraction * wing.root_chord;
  for (FlapSide side : {FlapSide::port, FlapSide::starboard}) {
    FlapMeshSpec spec;
    spec.wing = wing;
    spec.side = side;
    std::vector<ComponentMesh> parts;
    parts.push_back({"flap", flap_mesh_in_wing_frame(spec)});
    CompositeMesh composite(std::move(parts));
    const Mesh& ref = composite.reference_mesh();
    // The undeflected flap fills its place on the wing: wall nodes within x in [x_h, c], |y| in
    // [inner s, outer s] on its side.
    const auto& p = ref.patches()[ref.patch_index("flap:flap")];
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (Index f = p.first_face; f < p.first_face + p.num_faces; ++f)
      for (Index n : ref.face_nodes(f)) {
        const Vec3& x = ref.nodes()[static_cast<std::size_t>(n)];
        xmin = std::min(xmin, x[0]), xmax = std::max(xmax, x[0]), ymin = std::min(ymin, x[1]), ymax = std::max(ymax, x[1]);
      }
    EXPECT_NEAR(xmin, xh, 1e-12);
    EXPECT_NEAR(xmax, wing.root_chord, 1e-12);
    const double sign = side == FlapSide::port ? -1.0 : 1.0;
    EXPECT_NEAR(std::min(sign * ymin, sign * ymax), wing.flaps.inner * s, 1e-12) << to_string(side);
    EXPECT_NEAR(std::max(sign * ymin, sign * ymax), wing.flaps.outer * s, 1e-12) << to_string(side);

    for (double eta_deg : {-5.0, 2.5, 5.0}) {
      const double eta = eta_deg * kDeg;
      MotionNodeSpec w{"wing", "", "motion.wing", {}, {0.241, 0, 0}, {-1, 0, 0}, {}};
      MotionNodeSpec fl{"flap", "wing", "motion.flap", {}, {xh, 0, 0}, {0, 1, 0}, {}};
      fl.law.theta0 = eta;  // fixed law; about +y: trailing edge down for eta > 0
      const MotionTree tree({w, fl});
      composite.place_components(std::vector<RigidTransform>{tree.transform(1, 0.0)});
      const auto moved = composite.mesh().nodes();
      double err = 0.0, te_drop = 0.0;
      for (Index n = 0; n < ref.num_nodes(); ++n) {
        const Vec3& x = ref.nodes()[static_cast<std::size_t>(n)];
        const double dxh = x[0] - xh;
        const Vec3 expect{xh + dxh * std::cos(eta) + x[2] * std::sin(eta), x[1], -dxh * std::sin(eta) + x[2] * std::cos(eta)};
        err = std::max(err, norm({moved[static_cast<std::size_t>(n)][0] - expect[0], moved[static_cast<std::size_t>(n)][1] - expect[1],
                                  moved[static_cast<std::size_t>(n)][2] - expect[2]}));
        if (std::abs(x[0] - wing.root_chord) < 1e-12 && std::abs(x[2]) < 1e-12)
          te_drop = moved[static_cast<std::size_t>(n)][2];
      }
      EXPECT_LT(err, 1e-14) << to_string(side) << " eta " << eta_deg;  // m, round-off
      EXPECT_NEAR(te_drop, -L * std::sin(eta), 1e-14) << to_string(side) << " eta " << eta_deg;  // TE down for eta > 0
    }
  }
}

TEST(FlapMesh, CutOutWingHasNoWallInTheNotchAndKeepsThePresetUnchanged) {
  const DeltaWingSpec plain = delta65_spec();
  DeltaWingSpec cut = plain;
  cut.flaps.cut_out = true;
  const Mesh a = delta_wing_mesh(plain), b = delta_wing_mesh(cut);
  std::printf("delta65 coarse: %d cells; cut out: %d cells\n", a.num_cells(), b.num_cells());
  // No flap patches and no wall face inside the flap planform (shrunk by a hair); the notch faces are wall.
  for (const auto& p : b.patches()) EXPECT_TRUE(p.name == "wing" || p.name == "farfield") << p.name;
  const double xh = (1.0 - cut.flaps.chord_fraction) * cut.root_chord, s = cut.semi_span();
  const auto& wp = b.patches()[b.patch_index("wing")];
  Index in_flap = 0, on_notch_face = 0;
  for (Index f = wp.first_face; f < wp.first_face + wp.num_faces; ++f) {
    const Vec3& x = b.face_centroids()[static_cast<std::size_t>(f)];
    const double ay = std::abs(x[1]);
    if (x[0] > xh - cut.flaps.hinge_gap + 1e-9 && ay > cut.flaps.inner * s - cut.flaps.side_gap + 1e-9 &&
        ay < cut.flaps.outer * s + cut.flaps.side_gap - 1e-9)
      ++in_flap;
    if (std::abs(x[0] - (xh - cut.flaps.hinge_gap)) < 1e-12 && ay > cut.flaps.inner * s && ay < cut.flaps.outer * s) ++on_notch_face;
  }
  EXPECT_EQ(in_flap, 0);
  EXPECT_GT(on_notch_face, 0);
  // The wall area drops by the notches' upper and lower surfaces (4 x notch chord x notch span, up to
  // 1 / cos(bevel) on the bevels) and gains their faces (front and two sides, at most the thickness high).
  const double chord = cut.flaps.chord_fraction * cut.root_chord + cut.flaps.hinge_gap;
  const double span = (cut.flaps.outer - cut.flaps.inner) * s + 2.0 * cut.flaps.side_gap;
  const double planform = 4.0 * chord * span, faces = 2.0 * cut.thickness * (span + 2.0 * chord);
  const double removed = patch_area(a, "wing") + patch_area(a, "flap_port") + patch_area(a, "flap_starboard") - patch_area(b, "wing");
  std::printf("wall area removed %.6f m^2, bounds [%.6f, %.6f]\n", removed, planform - faces,
              planform / std::cos(cut.trailing_edge_bevel_deg * kDeg));
  EXPECT_GT(removed, planform - faces);
  EXPECT_LT(removed, planform / std::cos(cut.trailing_edge_bevel_deg * kDeg));
  DeltaWingSpec bad = cut;
  bad.flaps.side_gap = 0.5;
  EXPECT_NE(bad.validate().find("flaps.side_gap"), std::string::npos);
  bad = delta80_spec("sharp");
  bad.flaps.enabled = bad.flaps.cut_out = true;
  EXPECT_NE(bad.validate().find("flaps.cut_out"), std::string::npos) << bad.validate();
}

// Independent fringe check (as in overset_assembly_test): BFS face distance from field cells; holes
// within `layers` of a field cell, receptors farther than `layers` from field and from an overset
// boundary, field cells within `layers` of an overset boundary.
struct FringeCheck {
  Index holes_too_close = 0, receptors_far = 0, field_on_overset = 0;
};
FringeCheck check_fringe(const Mesh& mesh, std::span<const CellRole> roles, const std::vector<PatchBoundary>& bcs, int layers) {
  const auto nc = static_cast<std::size_t>(mesh.num_cells());
  std::vector<std::vector<Index>> nb(nc);
  for (Index f = 0; f < mesh.num_interior_faces(); ++f) {
    nb[static_cast<std::size_t>(mesh.face_owner(f))].push_back(mesh.face_neighbour(f));
    nb[static_cast<std::size_t>(mesh.face_neighbour(f))].push_back(mesh.face_owner(f));
  }
  auto bfs = [&](std::vector<int>& dist, std::deque<Index>& queue) {
    while (!queue.empty()) {
      const Index c = queue.front();
      queue.pop_front();
      for (Index n : nb[static_cast<std::size_t>(c)])
        if (dist[static_cast<std::size_t>(n)] < 0) {
          dist[static_cast<std::size_t>(n)] = dist[static_cast<std::size_t>(c)] + 1;
          queue.push_back(n);
        }
    }
  };
  std::vector<int> dist(nc, -1), from_overset(nc, -1);
  std::deque<Index> queue;
  for (std::size_t c = 0; c < nc; ++c)
    if (roles[c] == CellRole::field) dist[c] = 0, queue.push_back(static_cast<Index>(c));
  bfs(dist, queue);
  for (const auto& b : bcs) {
    if (b.kind != BoundaryKind::overset) continue;
    const auto& p = mesh.patches()[mesh.patch_index(b.patch)];
    for (Index f = p.first_face; f < p.first_face + p.num_faces; ++f)
      if (from_overset[static_cast<std::size_t>(mesh.face_owner(f))] < 0)
        from_overset[static_cast<std::size_t>(mesh.face_owner(f))] = 1, queue.push_back(mesh.face_owner(f));
  }
  bfs(from_overset, queue);
  FringeCheck out;
  for (std::size_t c = 0; c < nc; ++c) {
    if (roles[c] == CellRole::hole && dist[c] >= 0 && dist[c] <= layers) ++out.holes_too_close;
    const bool boundary_layer = from_overset[c] >= 1 && from_overset[c] <= layers;
    if ((roles[c] == CellRole::receptor || roles[c] == CellRole::orphan) && dist[c] > layers && !boundary_layer) ++out.receptors_far;
    if (boundary_layer && roles[c] == CellRole::field) ++out.field_on_overset;
  }
  return out;
}

// Background + wing (flap region cut out) + port and starboard flaps, the motion tree background -> wing
// -> flap_port / flap_starboard (antisymmetric: port trailing edge down for eta > 0, starboard up).
struct FlapCase {
  DeltaWingSpec wing = cut_out_wing();
  std::unique_ptr<CompositeMesh> composite;
  std::vector<PatchBoundary> bcs;
  std::unique_ptr<OversetAssembly> assembly;
  double setup_seconds = 0.0;
  FlapCase() {
    const auto t0 = std::chrono::steady_clock::now();
    BackgroundMeshSpec bg;  // the delta65 examples' background, smaller far field
    bg.lower = {-1.2, -1.0, -1.0};
    bg.upper = {3.2, 1.0, 1.0};
    bg.box_lower = {-0.6, -0.8, -0.8};
    bg.box_upper = {2.6, 0.8, 0.8};
    bg.box_spacing = 0.06;
    bg.stretching = 1.2;
    std::vector<ComponentMesh> parts;
    parts.push_back({"background", background_mesh(bg)});
    parts.push_back({"wing", delta_wing_mesh(wing)});
    for (FlapSide side : {FlapSide::port, FlapSide::starboard}) {
      FlapMeshSpec spec;
      spec.wing = wing;
      spec.side = side;
      parts.push_back({std::string("flap_") + to_string(side), flap_mesh_in_wing_frame(spec)});
    }
    composite = std::make_unique<CompositeMesh>(std::move(parts));
    bcs = {{"background:farfield", BoundaryKind::farfield, {}},  {"wing:wing", BoundaryKind::slip_wall, {}},
           {"wing:farfield", BoundaryKind::overset, {}},         {"flap_port:flap", BoundaryKind::slip_wall, {}},
           {"flap_port:overset", BoundaryKind::overset, {}},     {"flap_starboard:flap", BoundaryKind::slip_wall, {}},
           {"flap_starboard:overset", BoundaryKind::overset, {}}};
    assembly = std::make_unique<OversetAssembly>(*composite, bcs);
    setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  std::vector<RigidTransform> place(double phi, double eta) {
    const double xh = (1.0 - wing.flaps.chord_fraction) * wing.root_chord;
    MotionNodeSpec w{"wing", "", "motion.wing", {}, {0.241, 0, 0}, {-1, 0, 0}, {}};
    MotionNodeSpec port{"flap_port", "wing", "motion.flap_port", {}, {xh, 0, 0}, {0, 1, 0}, {}};
    MotionNodeSpec star{"flap_starboard", "wing", "motion.flap_starboard", {}, {xh, 0, 0}, {0, -1, 0}, {}};
    w.law.theta0 = phi;
    port.law.theta0 = star.law.theta0 = eta;
    const MotionTree tree({w, port, star});
    std::vector<RigidTransform> t{RigidTransform::identity(), tree.transform(0, 0.0), tree.transform(1, 0.0), tree.transform(2, 0.0)};
    composite->place_components(t);
    return t;
  }
};

// Checks one placement; returns the number of wing cells inside the deflected flaps.
Index check_position(FlapCase& fc, double phi_deg, double eta_deg) {
  const std::vector<RigidTransform> t = fc.place(phi_deg * kDeg, eta_deg * kDeg);
  fc.assembly->assemble();
  const OversetStatistics& s = fc.assembly->statistics();
  const auto roles = fc.assembly->roles();
  const Mesh& mesh = fc.composite->mesh();
  std::printf("phi %6.1f eta %5.2f deg: field %d receptor %d hole %d orphan %d uncovered %d defects %d "
              "low-quality %d min quality %.3f, %.3f s\n",
              phi_deg, eta_deg, s.field_cells, s.receptor_cells, s.hole_cells, s.orphan_cells, s.uncovered_cells,
              s.fringe_defects, s.low_quality_stencils, s.min_donor_quality, s.assembly_seconds);
  EXPECT_EQ(s.orphan_cells, 0) << phi_deg << " " << eta_deg;  // acceptance: zero orphans
  EXPECT_EQ(s.fringe_defects, 0) << phi_deg << " " << eta_deg;
  if (std::getenv("FLAP_TEST_DEBUG")) {  // where the defects are: field cells with a hole as face neighbour
    const auto& comps = fc.composite->components();
    const RigidTransform to_wing = t[1].inverse();
    int printed = 0;
    for (Index fa = 0; fa < mesh.num_interior_faces() && printed < 60; ++fa) {
      const Index o = mesh.face_owner(fa), n = mesh.face_neighbour(fa);
      const CellRole ro = roles[static_cast<std::size_t>(o)], rn = roles[static_cast<std::size_t>(n)];
      if (!((ro == CellRole::field && rn == CellRole::hole) || (rn == CellRole::field && ro == CellRole::hole))) continue;
      const Index field = ro == CellRole::field ? o : n;
      const Vec3 x = to_wing.apply(mesh.cell_centroids()[static_cast<std::size_t>(field)]);
      const Vec3 xh = to_wing.apply(mesh.cell_centroids()[static_cast<std::size_t>(field == o ? n : o)]);
      std::printf("  defect: field %s (%.5f %.5f %.5f) vol %.3g | hole (%.5f %.5f %.5f) vol %.3g (wing frame)\n",
                  comps[fc.composite->component_of_cell(field)].name.c_str(), x[0], x[1], x[2],
                  mesh.cell_volumes()[static_cast<std::size_t>(field)], xh[0], xh[1], xh[2],
                  mesh.cell_volumes()[static_cast<std::size_t>(field == o ? n : o)]);
      ++printed;
    }
    // Holes two face steps from a field cell (through one receptor).
    std::vector<std::vector<Index>> nb(static_cast<std::size_t>(mesh.num_cells()));
    for (Index fa = 0; fa < mesh.num_interior_faces(); ++fa) {
      nb[static_cast<std::size_t>(mesh.face_owner(fa))].push_back(mesh.face_neighbour(fa));
      nb[static_cast<std::size_t>(mesh.face_neighbour(fa))].push_back(mesh.face_owner(fa));
    }
    printed = 0;
    for (Index c = 0; c < mesh.num_cells() && printed < 40; ++c) {
      if (roles[static_cast<std::size_t>(c)] != CellRole::hole) continue;
      for (Index r : nb[static_cast<std::size_t>(c)]) {
        if (roles[static_cast<std::size_t>(r)] == CellRole::field) continue;
        Index near = -1;
        for (Index q : nb[static_cast<std::size_t>(r)])
          if (roles[static_cast<std::size_t>(q)] == CellRole::field) near = q;
        if (near < 0) continue;
        const Vec3 xq = to_wing.apply(mesh.cell_centroids()[static_cast<std::size_t>(near)]);
        std::printf("    field %s (%.5f %.5f %.5f) vol %.3g\n", comps[fc.composite->component_of_cell(near)].name.c_str(), xq[0], xq[1],
                    xq[2], mesh.cell_volumes()[static_cast<std::size_t>(near)]);
        const Vec3 p = mesh.cell_centroids()[static_cast<std::size_t>(near)];
        for (std::size_t k = 2; k < 4 && printed < 3; ++k)
          for (Index d = comps[k].first_cell; d < comps[k].first_cell + comps[k].num_cells; ++d) {
            Vec3 lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
            for (Index n : mesh.cell_nodes(d))
              for (int a = 0; a < 3; ++a)
                lo[a] = std::min(lo[a], mesh.nodes()[static_cast<std::size_t>(n)][a]), hi[a] = std::max(hi[a], mesh.nodes()[static_cast<std::size_t>(n)][a]);
            if (p[0] < lo[0] || p[0] > hi[0] || p[1] < lo[1] || p[1] > hi[1] || p[2] < lo[2] || p[2] > hi[2]) continue;
            std::printf("      in bbox of %s cell %d role %s vol %.3g\n", comps[k].name.c_str(), d - comps[k].first_cell,
                        to_string(roles[static_cast<std::size_t>(d)]), mesh.cell_volumes()[static_cast<std::size_t>(d)]);
          }
        const Vec3 x = to_wing.apply(mesh.cell_centroids()[static_cast<std::size_t>(c)]);
        const Vec3 xr = to_wing.apply(mesh.cell_centroids()[static_cast<std::size_t>(r)]);
        std::printf("  hole 2 from field: %s (%.5f %.5f %.5f) vol %.3g via %s %s (%.5f %.5f %.5f)\n",
                    comps[fc.composite->component_of_cell(c)].name.c_str(), x[0], x[1], x[2],
                    mesh.cell_volumes()[static_cast<std::size_t>(c)], to_string(roles[static_cast<std::size_t>(r)]),
                    comps[fc.composite->component_of_cell(r)].name.c_str(), xr[0], xr[1], xr[2]);
        ++printed;
        break;
      }
    }
  }
  if (const char* dir = std::getenv("FLAP_TEST_DUMP"); dir && std::abs(phi_deg) < 1e-9) {
    // Roles on the cut y = 0.65 s through the starboard flap (wing frame): the x-z faces of the wing's and
    // the flap's lattice cells that the plane crosses (for scripts/plot_flap_overset_roles.py).
    const std::string path = std::string(dir) + "/flap_roles_eta" + std::to_string(std::lround(eta_deg)) + ".csv";
    std::FILE* out = std::fopen(path.c_str(), "w");
    EXPECT_NE(out, nullptr) << path;
    if (!out) return 0;
    std::fprintf(out, "component,role,x0,z0,x1,z1,x2,z2,x3,z3\n");
    const double y0 = 0.65 * fc.wing.semi_span();
    const auto& comps = fc.composite->components();
    for (std::size_t k : {std::size_t{1}, std::size_t{3}})
      for (Index c = comps[k].first_cell; c < comps[k].first_cell + comps[k].num_cells; ++c) {
        const auto n = mesh.cell_nodes(c);
        double lo = 1e9, hi = -1e9;
        for (Index v : n) lo = std::min(lo, mesh.nodes()[static_cast<std::size_t>(v)][1]), hi = std::max(hi, mesh.nodes()[static_cast<std::size_t>(v)][1]);
        const Vec3& xc = mesh.cell_centroids()[static_cast<std::size_t>(c)];
        if (!(lo <= y0 && y0 < hi) || xc[0] < 0.38 || xc[0] > 0.54 || std::abs(xc[2]) > 0.03) continue;
        std::fprintf(out, "%s,%s", comps[k].name.c_str(), to_string(roles[static_cast<std::size_t>(c)]));
        for (int v : {0, 1, 5, 4})
          std::fprintf(out, ",%.7e,%.7e", mesh.nodes()[static_cast<std::size_t>(n[static_cast<std::size_t>(v)])][0],
                       mesh.nodes()[static_cast<std::size_t>(n[static_cast<std::size_t>(v)])][2]);
        std::fprintf(out, "\n");
      }
    std::fclose(out);
  }
  const FringeCheck f = check_fringe(mesh, roles, fc.bcs, 2);
  EXPECT_EQ(f.holes_too_close, 0) << phi_deg << " " << eta_deg;
  EXPECT_EQ(f.receptors_far, 0) << phi_deg << " " << eta_deg;
  EXPECT_EQ(f.field_on_overset, 0) << phi_deg << " " << eta_deg;
  // Wing and background cells whose centre lies inside an analytic deflected flap are holes.
  Index inside = 0, inside_not_hole = 0;
  const auto& comps = fc.composite->components();
  for (std::size_t k : {std::size_t{2}, std::size_t{3}}) {
    const RigidTransform to_flap = (t[k] * flap_hinge_pose(fc.wing, k == 2 ? FlapSide::port : FlapSide::starboard)).inverse();
    const double L = fc.wing.flaps.chord_fraction * fc.wing.root_chord, s_ = fc.wing.semi_span();
    for (std::size_t other : {std::size_t{0}, std::size_t{1}})
      for (Index c = comps[other].first_cell; c < comps[other].first_cell + comps[other].num_cells; ++c) {
        const Vec3 x = to_flap.apply(mesh.cell_centroids()[static_cast<std::size_t>(c)]);
        if (x[0] <= 0.0 || x[0] >= L || x[1] <= fc.wing.flaps.inner * s_ || x[1] >= fc.wing.flaps.outer * s_) continue;
        if (std::abs(x[2]) >= flap_half_thickness(fc.wing, x[0])) continue;
        ++inside;
        if (roles[static_cast<std::size_t>(c)] != CellRole::hole) ++inside_not_hole;
      }
  }
  EXPECT_EQ(inside_not_hole, 0) << phi_deg << " " << eta_deg;
  // The cells next to every wall are field cells (each body's own grid resolves its wall).
  Index wall_not_field = 0;
  for (const char* patch : {"wing:wing", "flap_port:flap", "flap_starboard:flap"}) {
    const auto& p = mesh.patches()[mesh.patch_index(patch)];
    for (Index f2 = p.first_face; f2 < p.first_face + p.num_faces; ++f2)
      if (roles[static_cast<std::size_t>(mesh.face_owner(f2))] != CellRole::field) ++wall_not_field;
  }
  EXPECT_EQ(wall_not_field, 0) << phi_deg << " " << eta_deg;
  return inside;
}

TEST(FlapMesh, OversetAssemblyOfWingAndFlapsHasNoOrphans) {
  FlapCase fc;
  std::printf("meshes + trees: %.2f s, %d cells (wing %d, each flap %d)\n", fc.setup_seconds, fc.composite->mesh().num_cells(),
              fc.composite->components()[1].num_cells, fc.composite->components()[2].num_cells);
  // eta = 0 on the level wing, then one cycle: 12 positions of a rolling wing (+-30 deg) with the flaps
  // deflecting (+-5 deg) out of phase; k = 0 and 6 are eta = +5 and -5 deg on the level wing.
  Index inside = check_position(fc, 0.0, 0.0);
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 12.0;
    inside += check_position(fc, 30.0 * std::sin(a), 5.0 * std::cos(a));
  }
  EXPECT_GT(inside, 0);  // the flaps' walls did cut the wing grid
}

}  // namespace
}  // namespace wingrock::fullorder
