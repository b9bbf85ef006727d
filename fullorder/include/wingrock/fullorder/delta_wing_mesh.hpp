#pragma once
// Built-in body-fitted hexahedral grids around thick delta wings (issue 4): the 80-degree wing of seed 002
// (rounded or sharp leading edges, bevelled trailing edge) and the 65-degree cropped delta of seeds 000/001
// with its trailing-edge flaps.
//
// Axes (mesh frame): x downstream from the apex (apex at the origin), y to starboard, z up; the wing's
// mid-plane is z = 0 and the wing sits at zero incidence (angle of attack enters through the free stream).
// Units: metres, degrees only where the key says _deg.
//
// Topology (H-H, one structured lattice): the lattice is mapped so that the wing surface lies on lattice
// surfaces, and the lattice cells inside the wing are removed (their faces become wall faces):
//   - x: far-field upstream -> apex -> (kink of a cropped leading edge, flap hinge) -> trailing edge ->
//     far-field downstream, clustered at the apex, the kink and the trailing edge;
//   - y: y = eta * s(x) across the wing (|eta| <= 1), s(x) the local semi-span, clustered toward the
//     leading edges; outboard, geometric stretching to the lateral far field. Ahead of the apex (and on the
//     first millimetres of the wing) s is held at min_semi_span: the apex is truncated to a tiny
//     rectangle of half-width min_semi_span (planform area error ~ min_semi_span^2 / tan(90 deg - sweep)).
//   - z: a "wing layer" of wing_layer_cells cells between the lower and upper surfaces z = -+h(x,y)/2 (h
//     the local thickness with edge shape and bevels), continued outside the planform as a thin sheet of
//     thickness edge_thickness; above and below, geometric stretching from wall_spacing to the far field.
//   The wing's edges therefore have a small flat tip of height edge_thickness (a "sharp" edge is a bevel
//   ending in that flat; a "rounded" edge a circular arc of radius leading_edge_radius clipped there).
//   Hexahedra only; the whole wing is meshed (no symmetry plane: the wing rolls).
//
// Patches: "wing" (all wing surface except flaps), "flap_port" and "flap_starboard" (only when the spec
// has flaps; faces whose centroid lies aft of the hinge line inside the flap's spanwise extent, so forces
// per flap can be integrated), "farfield" (the six sides of the lattice box).
//
// Levels: coarse / medium / fine double the cells in every direction (coarse is sized for a few-minute
// Euler solve, ~1e5 cells); wall_spacing is halved per level from the coarse value. cells_scale < 1 thins
// every lattice count of the level by that factor (campaign grids below coarse: 0.75 gives ~0.4x the
// cells) keeping the wall spacing and the clustering.

#include <string>
#include <string_view>

#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

enum class MeshLevel { coarse, medium, fine };
MeshLevel parse_mesh_level(std::string_view name);  // "coarse" | "medium" | "fine"; throws MeshError
const char* to_string(MeshLevel level);

// Trailing-edge flaps: plain flaps aft of an unswept hinge line x = root_chord * (1 - chord_fraction),
// spanning |y| in [inner, outer] * span / 2 on each side.
//   cut_out = false: the flaps are patches of the wing surface ("flap_port", "flap_starboard"), not
//     deflected (deflection_deg must be 0).
//   cut_out = true: the wing grid leaves the flap region open for flap component grids (flap_mesh.hpp)
//     that move relative to the wing: the notch x in [hinge - hinge_gap, root_chord], |y| in
//     [inner s - side_gap, outer s + side_gap] (s = span / 2) is not part of the wing (no wall faces there;
//     its lattice cells stay, to be hole-cut by the flap's walls in the overset assembly), the notch's
//     faces are "wing" wall, and the gaps between them and the flap (hinge_gap ahead of the hinge line,
//     side_gap at each side edge) hold hinge_gap_cells and side_gap_cells lattice cells. Needs a cropped wing whose notch lies
//     aft of the tip kink (the lattice has constant-y lines there). Patches: "wing", "farfield" only.
struct FlapSpec {
  bool enabled = false;
  double chord_fraction = 0.2;  // hinge at x = (1 - chord_fraction) * root_chord; in (0, 1)
  double inner = 0.2;           // inboard edge, fraction of the semi-span; in [0, outer)
  double outer = 0.9;           // outboard edge, fraction of the semi-span; in (inner, 1]
  double deflection_deg = 0.0;  // must be 0 (deflected flaps are flap components moved by the motion tree)
  bool cut_out = false;         // see above
  double hinge_gap = 0.003;     // m, cut_out: notch face ahead of the hinge line; > 0
  double side_gap = 0.003;      // m, cut_out: notch sides beyond the flap's side edges; > 0
  // cut_out: lattice cells across the hinge gap and across each side gap at the coarse level; in [2, 16].
  // The hinge gap needs more: the flap grid's side there swings with the deflection (flap_mesh.hpp).
  int hinge_gap_cells = 6;
  int side_gap_cells = 4;
};

// The far-field box in root chords from the wing: upstream of the apex, downstream of the trailing edge,
// lateral from the mid-plane y = 0, vertical from the mid-plane z = 0. Large for single-grid runs, small
// (~1 c around the centre of rotation, 4 c downstream; seed 002) for a near-body grid inside a background.
struct OuterExtent {
  double upstream = 5.0, downstream = 8.0, lateral = 5.0, vertical = 5.0;
};

struct DeltaWingSpec {
  // Planform. The leading edge runs straight from the apex (0, 0) to (root_chord - tip_chord, +-span/2),
  // the trailing edge is x = root_chord; tip_chord > 0 crops the tips (streamwise tip edges).
  double sweep_deg = 80.0;    // nominal leading-edge sweep; validate() checks it against the planform (0.5 deg)
  double root_chord = 1.090;  // m
  double span = 0.3875;       // m, tip to tip
  double tip_chord = 0.0;     // m, 0 = pointed tips
  double thickness = 0.0125;  // m, of the flat central part

  // Edges. leading_edge: "rounded" (circular arc of leading_edge_radius, tangent to the flat surfaces) or
  // "sharp" (symmetric bevel of leading_edge_bevel_deg per side); the same shape is used on cropped tips.
  std::string leading_edge = "rounded";
  double leading_edge_radius = 0.00625;  // m; <= thickness / 2
  double leading_edge_bevel_deg = 20.0;  // angle between each bevel face and the mid-plane; in (0, 60]
  double trailing_edge_bevel_deg = 20.0; // same, for the trailing edge (bevelled on both sides); in (0, 60]
  double edge_thickness = 0.0005;        // m, height of the flat tip left at every edge; in (0, thickness/2]
  double min_semi_span = 0.002;          // m, truncated apex half-width; > 0

  FlapSpec flaps;

  // Grid.
  MeshLevel level = MeshLevel::coarse;
  // First cell height normal to the wing at the coarse level (halved per level), m. The default suits
  // Euler. For RANS at 25 m/s (seed 002, Re_c = 1.8e6) y+ ~ 1 needs ~ 1.5e-5 m at the finest level used.
  double wall_spacing = 0.001;
  // Multiplies every lattice cell count of the level (each rounded, at least 2; the one-cell wing layer of
  // the coarse level and the flap gap counts are kept); in [0.4, 1].
  double cells_scale = 1.0;
  // Largest cell size in the outer blocks (upstream, downstream, outboard and above/below the near-wing
  // block) at the coarse level (halved per level), m; 0 = no cap (the level's counts). With a cap the
  // blocks get as many more cells as it needs: an overset near-body grid whose outer cells match the
  // background's spacing, so the grids exchange data at comparable resolution.
  double outer_spacing = 0.0;
  OuterExtent extent;

  std::string validate() const;  // empty when valid; else names the option and the violated constraint

  // Derived geometry.
  double semi_span() const { return 0.5 * span; }
  double kink_x() const { return root_chord - tip_chord; }  // where the leading edge meets the tip edge
  double planform_area() const { return 0.5 * span * (root_chord + tip_chord); }  // exact trapezoid/triangle
  double aspect_ratio() const { return span * span / planform_area(); }
};

// Presets. delta80_spec("rounded" | "sharp"): seed 002 Table 1 (c = 1.090 m, b = 0.3875 m, t = 12.5 mm;
// rounded leading edges, bevelled trailing edge; "sharp" is the sharp-edged flat-plate variant).
// delta65_spec(): seeds 000/001 (c = 0.482 m, b = 0.382 m, 65 deg leading-edge sweep, cropped tips with
// tip chord c - (b/2) / tan(25 deg), sharp edges, trailing-edge flaps). The seeds give neither the
// thickness nor the flap dimensions of the 65-degree model: the preset's values are assumptions,
// documented in docs/verification/fullorder.md.
DeltaWingSpec delta80_spec(std::string_view edge);
DeltaWingSpec delta65_spec();

// Half-thickness of the wing at (x, y), m: the upper surface is z = +value, the lower z = -value;
// edge_thickness / 2 outside the planform. For tests and plots.
double delta_wing_half_thickness(const DeltaWingSpec& spec, double x, double y);

Mesh delta_wing_mesh(const DeltaWingSpec& spec);

}  // namespace wingrock::fullorder
