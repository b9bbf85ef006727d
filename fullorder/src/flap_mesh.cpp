#include "wingrock/fullorder/flap_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "grid_distribution.hpp"

namespace wingrock::fullorder {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
int level_factor(MeshLevel level) { return level == MeshLevel::coarse ? 1 : level == MeshLevel::medium ? 2 : 4; }

struct FlapGeometry {
  double hinge = 0.0;              // x_h in the wing frame, m
  double chord = 0.0;              // L, m
  double y_in = 0.0, y_out = 0.0;  // side edges (flap frame y_f), m
  double h0 = 0.0, e = 0.0;        // half-thickness at the hinge and of the trailing-edge flat, m
  double tan_bevel = 0.0;
  double bevel_start = 0.0;        // x_f where the trailing-edge bevel begins (0 when it starts ahead)
};

FlapGeometry geometry(const DeltaWingSpec& w) {
  FlapGeometry g;
  g.chord = w.flaps.chord_fraction * w.root_chord;
  g.hinge = w.root_chord - g.chord;
  g.y_in = w.flaps.inner * w.semi_span();
  g.y_out = w.flaps.outer * w.semi_span();
  g.e = 0.5 * w.edge_thickness;
  g.tan_bevel = std::tan(w.trailing_edge_bevel_deg * kDeg);
  g.h0 = std::min(0.5 * w.thickness, g.e + g.chord * g.tan_bevel);
  g.bevel_start = std::max(0.0, g.chord - (g.h0 - g.e) / g.tan_bevel);
  return g;
}
}  // namespace

FlapSide parse_flap_side(std::string_view name) {
  if (name == "port") return FlapSide::port;
  if (name == "starboard") return FlapSide::starboard;
  throw MeshError("flap side '" + std::string(name) + "': expected port or starboard");
}

const char* to_string(FlapSide side) { return side == FlapSide::port ? "port" : "starboard"; }

std::string FlapMeshSpec::validate() const {
  if (const std::string p = wing.validate(); !p.empty()) return "wing: " + p;
  if (!wing.flaps.enabled) return "wing.flaps.enabled must be true (the flap's geometry comes from it)";
  const double gap = std::min(wing.flaps.hinge_gap, wing.flaps.side_gap);
  if (!(wing.flaps.hinge_gap > 0.0 && wing.flaps.side_gap > 0.0)) return "wing.flaps.hinge_gap and side_gap must be > 0";
  if (!(wall_spacing > 0.0 && wall_spacing < 0.1 * wing.thickness)) return "wall_spacing must be in (0, thickness / 10)";
  if (!(gap_margin > 0.0 && gap_margin < 0.5 * gap)) return "gap_margin must be in (0, min(hinge_gap, side_gap) / 2)";
  if (!(max_deflection_deg >= 0.0 && max_deflection_deg < 45.0)) return "max_deflection_deg must be in [0, 45)";
  // Rotating about the hinge axis moves the box side in the hinge gap, and the leading-edge corners
  // (x_f = 0, z_f = +-h0), by up to h0 sin(max_deflection) along x: the box side must stay in the gap.
  const FlapGeometry g = geometry(wing);
  const double swing = g.h0 * std::sin(max_deflection_deg * kDeg);
  if (!(gap_margin > 1.2 * swing))
    return "gap_margin must exceed 1.2 h0 sin(max_deflection_deg) = " + std::to_string(1.2 * swing) +
           " m (the box side in the hinge gap moves that much at the largest deflection)";
  if (!(downstream > 0.0 && downstream < 2.0 * g.chord)) return "downstream must be in (0, 2 flap chords)";
  if (!(vertical > 2.0 * g.h0 && vertical < 2.0 * g.chord)) return "vertical must be in (flap thickness, 2 flap chords)";
  return {};
}

double flap_half_thickness(const DeltaWingSpec& wing, double x_f) {
  const FlapGeometry g = geometry(wing);
  if (x_f <= 0.0) return g.h0;
  if (x_f >= g.chord) return g.e;
  return std::max(g.e, std::min(g.h0, g.e + (g.chord - x_f) * g.tan_bevel));
}

double flap_wetted_area(const DeltaWingSpec& wing) {
  const FlapGeometry g = geometry(wing);
  const double span = g.y_out - g.y_in;
  const double bevel = g.chord - g.bevel_start;
  const double cos_bevel = 1.0 / std::sqrt(1.0 + g.tan_bevel * g.tan_bevel);
  const double faces = 2.0 * span * (g.bevel_start + bevel / cos_bevel);  // upper and lower
  const double ends = span * (2.0 * g.h0 + 2.0 * g.e);                     // leading-edge face, trailing-edge flat
  const double section = 2.0 * (g.h0 * g.bevel_start + 0.5 * (g.h0 + g.e) * bevel);  // area of the chordwise section
  return faces + ends + 2.0 * section;
}

RigidTransform flap_hinge_pose(const DeltaWingSpec& wing, FlapSide side) {
  const FlapGeometry g = geometry(wing);
  RigidTransform pose = RigidTransform::from_translation({g.hinge, 0.0, 0.0});
  if (side == FlapSide::port) pose.rotation = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();  // 180 deg about x
  return pose;
}

Mesh flap_mesh(const FlapMeshSpec& spec) {
  if (const std::string p = spec.validate(); !p.empty()) throw MeshError("flap mesh: " + p);
  const int f = level_factor(spec.level);
  const DeltaWingSpec& w = spec.wing;
  const FlapGeometry g = geometry(w);
  // Across the part of each gap inside the box: twice the wing lattice's cells across the gap (uniform).
  const int n_hinge = 2 * w.flaps.hinge_gap_cells * f, n_side = 2 * w.flaps.side_gap_cells * f;

  // --- x_f: hinge gap (uniform), flap chord (clustered at both ends, a node where the bevel starts), wake.
  const double x_box = -(w.flaps.hinge_gap - spec.gap_margin);
  const double dx_gap = -x_box / n_hinge;
  std::vector<double> xs;
  for (int k = 0; k < n_hinge; ++k) xs.push_back(x_box + k * dx_gap);
  std::vector<double> chord_breaks{0.0};
  if (g.bevel_start > 1e-9 * g.chord) chord_breaks.push_back(g.bevel_start);
  chord_breaks.push_back(g.chord);
  const auto chord_size = [&](double x) {
    const double d = std::min(x, g.chord - x) / g.chord;
    return std::min(1.0, 0.1 + 2.5 * d);
  };
  const std::vector<double> x_flap = detail::distribute(chord_breaks, 28 * f, chord_size);
  xs.insert(xs.end(), x_flap.begin(), x_flap.end());
  const int i_le = n_hinge, i_te = static_cast<int>(xs.size()) - 1;
  const double dx_te = x_flap.back() - x_flap[x_flap.size() - 2];
  const std::vector<double> x_wake = detail::geometric_cells(spec.downstream, 10 * f, dx_te);
  for (std::size_t n = 1; n < x_wake.size(); ++n) xs.push_back(g.chord + x_wake[n]);
  const int ni = static_cast<int>(xs.size()) - 1;

  // --- y_f: inner gap, flap span (clustered at the side edges), outer gap.
  const double y_lo = g.y_in - w.flaps.side_gap + spec.gap_margin, y_hi = g.y_out + w.flaps.side_gap - spec.gap_margin;
  const double dy_gap = (g.y_in - y_lo) / n_side;
  std::vector<double> ys;
  for (int k = 0; k < n_side; ++k) ys.push_back(y_lo + k * dy_gap);
  const double span = g.y_out - g.y_in;
  const auto span_size = [&](double y) {
    const double d = std::min(y - g.y_in, g.y_out - y) / span;
    return std::min(1.0, 0.08 + 4.0 * d);
  };
  const std::vector<double> y_flap = detail::distribute({g.y_in, g.y_out}, 28 * f, span_size);
  ys.insert(ys.end(), y_flap.begin(), y_flap.end());
  const int j_in = n_side, j_out = static_cast<int>(ys.size()) - 1;
  for (int k = 1; k <= n_side; ++k) ys.push_back(g.y_out + k * dy_gap);
  ys.back() = y_hi;
  const int nj = static_cast<int>(ys.size()) - 1;

  // --- z_f: the flap layer (nw cells between the lower and upper surfaces z = -+h(x_f), continued at the
  // leading-edge thickness into the gap and at the trailing-edge flat into the wake), then geometric from
  // wall_spacing to the box top and bottom.
  const int nw = 4 * f, nz = 12 * f;
  const std::vector<double> zeta = detail::geometric_cells(spec.vertical - g.h0, nz, spec.wall_spacing / f);
  const int nk = 2 * nz + nw, k_lo = nz, k_hi = nz + nw;
  const auto node = [&](int i, int j, int k) { return static_cast<Index>(i + (ni + 1) * (j + (nj + 1) * k)); };
  std::vector<Vec3> nodes(static_cast<std::size_t>((ni + 1) * (nj + 1) * (nk + 1)));
  for (int i = 0; i <= ni; ++i) {
    const double x = xs[static_cast<std::size_t>(i)];
    const double h = flap_half_thickness(w, x);
    const double stretch = (spec.vertical - h) / (spec.vertical - g.h0);  // the layer's top to the box top
    for (int k = 0; k <= nk; ++k) {
      double z;
      if (k >= k_hi) {
        z = h + zeta[static_cast<std::size_t>(k - k_hi)] * stretch;
      } else if (k <= k_lo) {
        z = -h - zeta[static_cast<std::size_t>(k_lo - k)] * stretch;
      } else {
        z = -h + 2.0 * h * (k - k_lo) / nw;
      }
      for (int j = 0; j <= nj; ++j) nodes[static_cast<std::size_t>(node(i, j, k))] = {x, ys[static_cast<std::size_t>(j)], z};
    }
  }

  // --- cells: the box minus the flap.
  const auto inside_flap = [&](int i, int j, int k) {
    return i >= i_le && i < i_te && j >= j_in && j < j_out && k >= k_lo && k < k_hi;
  };
  MeshBuilder builder(nodes);
  builder.declare_patch("flap");
  builder.declare_patch("overset");
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        if (inside_flap(i, j, k)) continue;
        const std::array<Index, 8> h = {node(i, j, k),         node(i + 1, j, k),         node(i + 1, j + 1, k),
                                        node(i, j + 1, k),     node(i, j, k + 1),         node(i + 1, j, k + 1),
                                        node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
        builder.add_cell(CellType::hexa, h);
        const struct { int di, dj, dk; std::array<Index, 4> n; } sides[6] = {
            {-1, 0, 0, {h[0], h[3], h[7], h[4]}}, {1, 0, 0, {h[1], h[2], h[6], h[5]}},
            {0, -1, 0, {h[0], h[1], h[5], h[4]}}, {0, 1, 0, {h[3], h[2], h[6], h[7]}},
            {0, 0, -1, {h[0], h[1], h[2], h[3]}}, {0, 0, 1, {h[4], h[5], h[6], h[7]}}};
        for (const auto& side : sides) {
          const int a = i + side.di, b = j + side.dj, c = k + side.dk;
          if (a < 0 || a >= ni || b < 0 || b >= nj || c < 0 || c >= nk) {
            builder.add_boundary_face(side.n, "overset");
          } else if (inside_flap(a, b, c)) {
            builder.add_boundary_face(side.n, "flap");
          }
        }
      }
  return std::move(builder).build();
}

Mesh flap_mesh_in_wing_frame(const FlapMeshSpec& spec) {
  Mesh mesh = flap_mesh(spec);
  mesh.move_nodes(flap_hinge_pose(spec.wing, spec.side).apply(mesh.nodes()));
  return mesh;
}

}  // namespace wingrock::fullorder
