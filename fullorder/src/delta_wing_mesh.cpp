#include "wingrock/fullorder/delta_wing_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "grid_distribution.hpp"

namespace wingrock::fullorder {

MeshLevel parse_mesh_level(std::string_view name) {
  if (name == "coarse") return MeshLevel::coarse;
  if (name == "medium") return MeshLevel::medium;
  if (name == "fine") return MeshLevel::fine;
  throw MeshError("mesh level '" + std::string(name) + "': expected coarse, medium or fine");
}

const char* to_string(MeshLevel level) {
  switch (level) {
    case MeshLevel::coarse: return "coarse";
    case MeshLevel::medium: return "medium";
    case MeshLevel::fine: return "fine";
  }
  return "?";
}

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
int level_factor(MeshLevel level) { return level == MeshLevel::coarse ? 1 : level == MeshLevel::medium ? 2 : 4; }
}  // namespace

std::string DeltaWingSpec::validate() const {
  if (!(root_chord > 0.0)) return "root_chord must be > 0";
  if (!(span > 0.0)) return "span must be > 0";
  if (!(tip_chord >= 0.0 && tip_chord < root_chord)) return "tip_chord must be in [0, root_chord)";
  if (!(thickness > 0.0 && thickness < 0.2 * root_chord)) return "thickness must be in (0, 0.2 root_chord)";
  const double sweep = std::atan2(kink_x(), semi_span()) / kDeg;
  if (!(std::abs(sweep - sweep_deg) <= 0.5))
    return "sweep_deg = " + std::to_string(sweep_deg) + " disagrees with the planform (root_chord, span, tip_chord give " +
           std::to_string(sweep) + " deg; tolerance 0.5 deg)";
  if (leading_edge != "rounded" && leading_edge != "sharp") return "leading_edge must be \"rounded\" or \"sharp\"";
  if (!(leading_edge_radius > 0.0 && leading_edge_radius <= 0.5 * thickness))
    return "leading_edge_radius must be in (0, thickness / 2]";
  if (!(leading_edge_bevel_deg > 0.0 && leading_edge_bevel_deg <= 60.0)) return "leading_edge_bevel_deg must be in (0, 60]";
  if (!(trailing_edge_bevel_deg > 0.0 && trailing_edge_bevel_deg <= 60.0))
    return "trailing_edge_bevel_deg must be in (0, 60]";
  if (!(edge_thickness > 0.0 && edge_thickness <= 0.5 * thickness)) return "edge_thickness must be in (0, thickness / 2]";
  if (!(min_semi_span > 0.0 && min_semi_span < 0.1 * semi_span())) return "min_semi_span must be in (0, 0.1 span / 2)";
  if (flaps.enabled) {
    if (!(flaps.chord_fraction > 0.0 && flaps.chord_fraction < 1.0)) return "flaps.chord_fraction must be in (0, 1)";
    if (!(flaps.inner >= 0.0 && flaps.inner < flaps.outer)) return "flaps.inner must be in [0, flaps.outer)";
    if (!(flaps.outer <= 1.0)) return "flaps.outer must be <= 1";
    if (flaps.deflection_deg != 0.0)
      return "flaps.deflection_deg must be 0 (deflected flaps are flap component grids moved by the motion tree)";
    const double hinge = (1.0 - flaps.chord_fraction) * root_chord;
    if (std::abs(hinge - kink_x()) < 0.01 * root_chord && hinge != kink_x())
      return "flaps.chord_fraction puts the hinge within 0.01 root_chord of the tip kink (too thin a cell row)";
    if (flaps.cut_out) {
      if (!(flaps.hinge_gap > 0.0 && flaps.hinge_gap < 0.5 * flaps.chord_fraction * root_chord))
        return "flaps.hinge_gap must be in (0, flap chord / 2)";
      if (!(flaps.side_gap > 0.0 && flaps.side_gap < 0.25 * (flaps.outer - flaps.inner) * semi_span()))
        return "flaps.side_gap must be in (0, flap span / 4)";
      if (!(flaps.hinge_gap_cells >= 2 && flaps.hinge_gap_cells <= 16)) return "flaps.hinge_gap_cells must be in [2, 16]";
      if (!(flaps.side_gap_cells >= 2 && flaps.side_gap_cells <= 16)) return "flaps.side_gap_cells must be in [2, 16]";
      if (!(tip_chord > 0.0 && hinge - flaps.hinge_gap > kink_x() + 0.01 * root_chord))
        return "flaps.cut_out needs a cropped wing (tip_chord > 0) with the notch (hinge - hinge_gap) at least 0.01 "
               "root_chord aft of the tip kink";
      if (!(flaps.inner * semi_span() - flaps.side_gap > 0.05 * semi_span()))
        return "flaps.inner: the notch (inner s - side_gap) must stay 0.05 semi-spans off the root";
      if (!(flaps.outer * semi_span() + flaps.side_gap < 0.98 * semi_span()))
        return "flaps.outer: the notch (outer s + side_gap) must leave 2 % of the semi-span of wing at the tip";
    }
  }
  if (!(wall_spacing > 0.0 && wall_spacing < 0.01 * root_chord)) return "wall_spacing must be in (0, 0.01 root_chord)";
  if (!(outer_spacing >= 0.0)) return "outer_spacing must be >= 0 (0: no cap)";
  if (!(cells_scale >= 0.4 && cells_scale <= 1.0)) return "cells_scale must be in [0.4, 1]";
  if (!(extent.upstream >= 0.2 && extent.downstream >= 0.2 && extent.lateral >= 0.2 && extent.vertical >= 0.2))
    return "extent.upstream, downstream, lateral and vertical must be >= 0.2 root chords";
  if (!(extent.lateral * root_chord > 1.2 * semi_span())) return "extent.lateral must reach beyond 1.2 semi-spans";
  if (!(extent.vertical * root_chord > 20.0 * thickness)) return "extent.vertical must exceed 20 thicknesses";
  return {};
}

DeltaWingSpec delta80_spec(std::string_view edge) {
  DeltaWingSpec s;  // the defaults are seed 002's wing
  if (edge != "rounded" && edge != "sharp")
    throw MeshError("delta80_spec: edge '" + std::string(edge) + "': expected rounded or sharp");
  s.leading_edge = std::string(edge);
  s.sweep_deg = std::atan2(s.root_chord, s.semi_span()) / kDeg;  // 79.92 deg from c and b (Table 1 says 80)
  return s;
}

DeltaWingSpec delta65_spec() {
  DeltaWingSpec s;
  s.sweep_deg = 65.0;
  s.root_chord = 0.482;
  s.span = 0.382;
  s.tip_chord = s.root_chord - s.semi_span() / std::tan(25.0 * kDeg);  // 0.0724 m
  s.thickness = 0.01;        // assumption (not in the seeds): ~2 % of the chord
  s.leading_edge = "sharp";  // seed 001: "sharp leading-edge delta wing"
  s.leading_edge_radius = 0.5 * s.thickness;
  s.edge_thickness = 0.0004;
  s.min_semi_span = 0.001;
  s.wall_spacing = 0.0005;
  s.flaps.enabled = true;    // dimensions assumed: hinge aft of the kink, outer 60 % of the semi-span
  s.flaps.chord_fraction = 0.12;
  s.flaps.inner = 0.35;
  s.flaps.outer = 0.95;
  return s;
}

namespace {

double point_segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double t = std::clamp(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(px - ax - t * dx, py - ay - t * dy);
}

// Replaces the nodes of a sorted distribution inside (a - h, b + h) (h = (b - a) / n, so no sliver is
// left next to the gap) by n uniform cells on [a, b].
void insert_gap(std::vector<double>& nodes, double a, double b, int n) {
  const double h = (b - a) / n;
  std::vector<double> out;
  for (double x : nodes)
    if (!(x > a - h && x < b + h)) out.push_back(x);
  for (int k = 0; k <= n; ++k) out.push_back(k == n ? b : a + k * h);
  std::sort(out.begin(), out.end());
  nodes.swap(out);
}

// Local semi-span of the lattice: the planform's, held at min_semi_span near and ahead of the apex.
double lattice_semi_span(const DeltaWingSpec& s, double x) {
  if (x <= 0.0) return s.min_semi_span;
  if (x >= s.root_chord) return s.semi_span();
  return std::max(s.min_semi_span, std::min(s.semi_span(), x * s.semi_span() / s.kink_x()));
}

}  // namespace

double delta_wing_half_thickness(const DeltaWingSpec& s, double x, double y) {
  const double e = 0.5 * s.edge_thickness, half = 0.5 * s.thickness;
  const double ay = std::abs(y);
  if (x <= 0.0 || x >= s.root_chord || ay >= lattice_semi_span(s, x)) return e;
  // Distance to the side edge: the leading edge segment and, on cropped wings, the streamwise tip edge.
  double d = point_segment_distance(x, ay, 0.0, 0.0, s.kink_x(), s.semi_span());
  if (s.tip_chord > 0.0) d = std::min(d, point_segment_distance(x, ay, s.kink_x(), s.semi_span(), s.root_chord, s.semi_span()));
  if (ay > x * s.semi_span() / s.kink_x()) d = 0.0;  // inside the truncated apex, outboard of the true edge
  double side;
  if (s.leading_edge == "sharp") {
    side = e + d * std::tan(s.leading_edge_bevel_deg * kDeg);
  } else {
    const double r = s.leading_edge_radius;
    side = (half - r) + (d < r ? std::sqrt(std::max(0.0, r * r - (r - d) * (r - d))) : r);
  }
  const double trailing = e + (s.root_chord - x) * std::tan(s.trailing_edge_bevel_deg * kDeg);
  return std::max(e, std::min({half, side, trailing}));
}

Mesh delta_wing_mesh(const DeltaWingSpec& s) {
  if (const std::string problem = s.validate(); !problem.empty()) throw MeshError("delta wing mesh: " + problem);
  const int f = level_factor(s.level);
  // Lattice counts of the level thinned by cells_scale.
  const auto count = [&](int coarse) { return std::max(2, static_cast<int>(std::lround(coarse * f * s.cells_scale))); };
  const double c = s.root_chord, b2 = s.semi_span();

  // --- x: far field upstream, wing (break points at the kink and the hinge), far field downstream.
  std::vector<double> wing_breaks{0.0};
  if (s.tip_chord > 0.0) wing_breaks.push_back(s.kink_x());
  const double hinge = (1.0 - s.flaps.chord_fraction) * c;
  if (s.flaps.enabled && std::abs(hinge - s.kink_x()) > 1e-12) wing_breaks.push_back(hinge);
  wing_breaks.push_back(c);
  std::sort(wing_breaks.begin(), wing_breaks.end());
  // Relative cell size: fine at the apex (vortex origin), the trailing edge and the kink.
  const auto chord_size = [&](double x) {
    double d = std::min(x, c - x) / c;
    if (s.tip_chord > 0.0) d = std::min(d, std::abs(x - s.kink_x()) / c);
    return std::min(1.0, 0.12 + 2.5 * d);
  };
  std::vector<double> x_wing = detail::distribute(wing_breaks, count(32), chord_size);
  const bool cut = s.flaps.enabled && s.flaps.cut_out;
  if (cut) insert_gap(x_wing, hinge - s.flaps.hinge_gap, hinge, s.flaps.hinge_gap_cells * f);
  const double dx_apex = x_wing[1] - x_wing[0], dx_te = x_wing.back() - x_wing[x_wing.size() - 2];
  const double cap = s.outer_spacing / f;
  const auto capped = [&](double length, int n, double first) {
    return detail::geometric_cells(length, detail::geometric_cells_capped_count(length, n, first, cap), first);
  };
  const std::vector<double> x_up = capped(s.extent.upstream * c, count(12), dx_apex);
  const std::vector<double> x_down = capped(s.extent.downstream * c, count(14), dx_te);
  std::vector<double> xs;
  for (auto it = x_up.rbegin(); it != x_up.rend(); ++it) xs.push_back(-*it);
  xs.pop_back();  // the apex comes with the wing
  const int i_apex = static_cast<int>(xs.size());
  xs.insert(xs.end(), x_wing.begin(), x_wing.end());
  const int i_te = static_cast<int>(xs.size()) - 1;
  for (std::size_t n = 1; n < x_down.size(); ++n) xs.push_back(c + x_down[n]);
  const int ni = static_cast<int>(xs.size()) - 1;

  // --- eta across one semi-span (0 at the root, 1 at the edge), break points at the flap edges on
  // cropped wings (where the flaps sit at constant semi-span).
  std::vector<double> eta_breaks{0.0, 1.0};
  if (s.flaps.enabled) {
    if (s.flaps.inner > 0.0) eta_breaks.push_back(s.flaps.inner);
    if (s.flaps.outer < 1.0) eta_breaks.push_back(s.flaps.outer);
  }
  std::sort(eta_breaks.begin(), eta_breaks.end());
  const auto span_size = [](double eta) { return std::min(1.0, 0.15 + 1.4 * (1.0 - eta)); };
  std::vector<double> eta = detail::distribute(eta_breaks, count(14), span_size);
  const double eta_notch_in = s.flaps.inner - s.flaps.side_gap / b2, eta_notch_out = s.flaps.outer + s.flaps.side_gap / b2;
  if (cut) {
    insert_gap(eta, eta_notch_in, s.flaps.inner, s.flaps.side_gap_cells * f);
    insert_gap(eta, s.flaps.outer, eta_notch_out, s.flaps.side_gap_cells * f);
  }
  const int ns = static_cast<int>(eta.size()) - 1;
  const double deta_edge = eta[static_cast<std::size_t>(ns)] - eta[static_cast<std::size_t>(ns - 1)];
  const double y_far = s.extent.lateral * c;
  // Outboard cells per side: one count for every x station (a lattice), the most any station's cap needs.
  int no = count(10);
  for (const double x : xs) {
    const double se = lattice_semi_span(s, x);
    no = std::max(no, detail::geometric_cells_capped_count(y_far - se, count(10), deta_edge * std::max(se, 0.1 * b2), cap));
  }
  const int nj = 2 * (ns + no);
  const int j_root = ns + no;  // lattice index of eta = 0

  // --- z above the mid-plane surface: near-wing block (to 0.6 semi-spans, where the vortices are) from
  // wall_spacing, then geometric to the far field.
  const double ds = s.wall_spacing / f;
  const double near = std::min(0.6 * b2, 0.5 * s.extent.vertical * c);
  const std::vector<double> z_near = detail::geometric_cells(near, count(12), ds);
  const double dz_last = z_near.back() - z_near[z_near.size() - 2];
  const std::vector<double> z_far = capped(s.extent.vertical * c - near, count(6), dz_last);
  std::vector<double> zeta = z_near;  // distance above the surface at the reference height, 0 .. vertical * c
  for (std::size_t n = 1; n < z_far.size(); ++n) zeta.push_back(near + z_far[n]);
  const int nz = static_cast<int>(zeta.size()) - 1;  // cells above (and below) the wing layer
  const int nw = f;                                  // cells through the wing layer
  const int nk = 2 * nz + nw;
  const int k_lo = nz, k_hi = nz + nw;
  const double z_far_abs = s.extent.vertical * c;

  // Inside a cut-out notch (strictly: its faces stay on the wing) the lattice follows the flap's profile
  // (the wing's thickness at the hinge with the trailing-edge bevel, no tip bevel), so that the lattice
  // cells there are the flap's body at zero deflection: all of them hole-cut by the flap's wall, none thin.
  const double x_notch_face = hinge - s.flaps.hinge_gap;
  const double y_notch_in = s.flaps.inner * b2 - s.flaps.side_gap, y_notch_out = s.flaps.outer * b2 + s.flaps.side_gap;
  const auto in_notch = [&](double x, double y) {
    const double tol = 1e-9 * c;
    return cut && x > x_notch_face + tol && std::abs(y) > y_notch_in + tol && std::abs(y) < y_notch_out - tol;
  };
  const auto notch_half_thickness = [&](double x) {
    const double e = 0.5 * s.edge_thickness;
    return std::max(e, std::min(0.5 * s.thickness, e + (c - x) * std::tan(s.trailing_edge_bevel_deg * kDeg)));
  };

  // --- nodes
  const auto node = [&](int i, int j, int k) { return static_cast<Index>(i + (ni + 1) * (j + (nj + 1) * k)); };
  std::vector<Vec3> nodes(static_cast<std::size_t>((ni + 1) * (nj + 1) * (nk + 1)));
  std::vector<double> y_of_j(static_cast<std::size_t>(nj + 1));
  for (int i = 0; i <= ni; ++i) {
    const double x = xs[static_cast<std::size_t>(i)];
    const double se = lattice_semi_span(s, x);
    // Outboard: geometric from the edge spacing (not below a tenth of the mid-wing one) to the side.
    const double first = deta_edge * std::max(se, 0.1 * b2);
    const std::vector<double> y_out = detail::geometric_cells(y_far - se, no, first);
    for (int j = 0; j <= nj; ++j) {
      const int m = std::abs(j - j_root);
      const double sign = j < j_root ? -1.0 : 1.0;
      y_of_j[static_cast<std::size_t>(j)] =
          m <= ns ? sign * eta[static_cast<std::size_t>(m)] * se : sign * (se + y_out[static_cast<std::size_t>(m - ns)]);
    }
    for (int j = 0; j <= nj; ++j) {
      const double y = y_of_j[static_cast<std::size_t>(j)];
      const double h = in_notch(x, y) ? notch_half_thickness(x) : delta_wing_half_thickness(s, x, y);
      for (int k = 0; k <= nk; ++k) {
        double z;
        if (k >= k_hi) {
          z = h + zeta[static_cast<std::size_t>(k - k_hi)] * (z_far_abs - h) / z_far_abs;
        } else if (k <= k_lo) {
          z = -h - zeta[static_cast<std::size_t>(k_lo - k)] * (z_far_abs - h) / z_far_abs;
        } else {
          z = -h + 2.0 * h * (k - k_lo) / nw;
        }
        nodes[static_cast<std::size_t>(node(i, j, k))] = {x, y, z};
      }
    }
  }

  // --- cells: the lattice minus the wing's cells
  const int j_lo = j_root - ns, j_hi = j_root + ns;  // wing: j in [j_lo, j_hi)
  // The notch of a cut-out flap region (cells of the lattice, both sides): x from the notch face, |eta|
  // between the notch sides.
  const double x_notch = hinge - s.flaps.hinge_gap;
  const double tol_x = 1e-9 * c, tol_eta = 1e-9;
  std::vector<std::uint8_t> notch_i(static_cast<std::size_t>(ni), 0), notch_j(static_cast<std::size_t>(nj), 0);
  if (cut) {
    for (int i = 0; i < ni; ++i) notch_i[static_cast<std::size_t>(i)] = xs[static_cast<std::size_t>(i)] >= x_notch - tol_x;
    const auto eta_node = [&](int j) { return std::abs(j - j_root) <= ns ? eta[static_cast<std::size_t>(std::abs(j - j_root))] : 2.0; };
    for (int j = 0; j < nj; ++j) {
      const double e0 = std::min(eta_node(j), eta_node(j + 1)), e1 = std::max(eta_node(j), eta_node(j + 1));
      notch_j[static_cast<std::size_t>(j)] = e0 >= eta_notch_in - tol_eta && e1 <= eta_notch_out + tol_eta;
    }
  }
  const auto inside_wing = [&](int i, int j, int k) {
    return i >= i_apex && i < i_te && j >= j_lo && j < j_hi && k >= k_lo && k < k_hi &&
           !(notch_i[static_cast<std::size_t>(i)] && notch_j[static_cast<std::size_t>(j)]);
  };
  // Compact the node numbering to the nodes the kept cells use.
  std::vector<Index> renumber(nodes.size(), -1);
  std::vector<Vec3> used;
  used.reserve(nodes.size());
  const auto use = [&](Index n) {
    Index& r = renumber[static_cast<std::size_t>(n)];
    if (r < 0) {
      r = static_cast<Index>(used.size());
      used.push_back(nodes[static_cast<std::size_t>(n)]);
    }
    return r;
  };
  std::vector<std::array<Index, 8>> cells;
  cells.reserve(static_cast<std::size_t>(ni) * nj * nk);
  struct Face { std::array<Index, 4> n; int patch; };
  std::vector<Face> faces;
  const double y_flap_in = s.flaps.inner * b2, y_flap_out = s.flaps.outer * b2;
  enum { kWing = 0, kFlapPort = 1, kFlapStarboard = 2, kFarfield = 3 };
  const auto wall_patch = [&](const std::array<Index, 4>& fn) {
    if (!s.flaps.enabled || cut) return int{kWing};
    double cx = 0.0, cy = 0.0;
    for (Index n : fn) {
      cx += 0.25 * nodes[static_cast<std::size_t>(n)][0];
      cy += 0.25 * nodes[static_cast<std::size_t>(n)][1];
    }
    const double tol = 1e-9 * c;
    if (cx > hinge + tol && std::abs(cy) > y_flap_in - tol && std::abs(cy) < y_flap_out + tol)
      return cy < 0.0 ? int{kFlapPort} : int{kFlapStarboard};
    return int{kWing};
  };
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        if (inside_wing(i, j, k)) continue;
        const Index h[8] = {node(i, j, k),         node(i + 1, j, k),         node(i + 1, j + 1, k),
                            node(i, j + 1, k),     node(i, j, k + 1),         node(i + 1, j, k + 1),
                            node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
        cells.push_back({h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7]});
        // The six sides: (neighbour offset, the face's lattice nodes).
        const struct { int di, dj, dk; std::array<Index, 4> n; } sides[6] = {
            {-1, 0, 0, {h[0], h[3], h[7], h[4]}}, {1, 0, 0, {h[1], h[2], h[6], h[5]}},
            {0, -1, 0, {h[0], h[1], h[5], h[4]}}, {0, 1, 0, {h[3], h[2], h[6], h[7]}},
            {0, 0, -1, {h[0], h[1], h[2], h[3]}}, {0, 0, 1, {h[4], h[5], h[6], h[7]}}};
        for (const auto& side : sides) {
          const int a = i + side.di, bj = j + side.dj, ck = k + side.dk;
          if (a < 0 || a >= ni || bj < 0 || bj >= nj || ck < 0 || ck >= nk) {
            faces.push_back({side.n, kFarfield});
          } else if (inside_wing(a, bj, ck)) {
            faces.push_back({side.n, wall_patch(side.n)});
          }
        }
      }
  for (auto& cell : cells)
    for (Index& n : cell) n = use(n);
  for (auto& face : faces)
    for (Index& n : face.n) n = renumber[static_cast<std::size_t>(n)];

  MeshBuilder builder(std::move(used));
  const char* names[4] = {"wing", "flap_port", "flap_starboard", "farfield"};
  for (const char* name : names) builder.declare_patch(name);
  for (const auto& cell : cells) builder.add_cell(CellType::hexa, cell);
  for (const auto& face : faces) builder.add_boundary_face(face.n, names[face.patch]);
  return std::move(builder).build();
}

}  // namespace wingrock::fullorder
