#pragma once
// Flap component grids (issue 5): a small body-fitted hexahedral grid around ONE plain trailing-edge flap of
// a delta wing (delta_wing_mesh.hpp, FlapSpec), to move relative to the wing as an overset component
// (motion tree background -> wing -> flap, as TAU's chimera in seeds 000/001).
//
// Flap geometry (from DeltaWingSpec::flaps): a plate from the hinge line x_h = (1 - chord_fraction) c to
// the trailing edge x = c (chord = chord_fraction * root chord), spanning |y| in [inner, outer] * span / 2,
// of the wing's thickness at the hinge with the wing's trailing-edge bevel (and its flat tip of
// edge_thickness); square leading-edge and side faces. Half-thickness: flap_half_thickness(). The wing
// grid with FlapSpec::cut_out leaves the notch [x_h - hinge_gap, c] x [inner s - side_gap, outer s +
// side_gap] for it, so the flap's walls never touch the wing's (real flap models have these gaps).
//
// Flap frame (the grid's own coordinates, metres): origin on the hinge line at y = 0 of the wing, on the
// wing's mid-plane; x_f downstream along the flap chord, y_f along the hinge line outboard, z_f = x_f x y_f.
// For the starboard flap the frame is the wing frame translated to (x_h, 0, 0); for the port flap it is
// also turned by 180 deg about x (y_f = -y, z_f = -z). The flap occupies x_f in [0, L], y_f in [inner s,
// outer s], |z_f| <= flap_half_thickness(x_f) in both cases (s = span / 2, L = chord_fraction c): the two
// grids are identical in their own frames. flap_hinge_pose() maps the flap frame to the wing frame.
// Deflection is a rotation about the hinge axis (the y_f axis): in the wing frame (x downstream, z up) a
// rotation about +y by eta puts the trailing edge down, for either flap.
//
// Grid (H lattice, like delta_wing_mesh): a box x_f in [-(hinge_gap - gap_margin), L + downstream],
// y_f in [inner s - side_gap + gap_margin, outer s + side_gap - gap_margin], |z_f| <= vertical, mapped
// so the flap surface lies on lattice surfaces; the lattice cells inside the flap are removed. The box
// starts inside the gaps, gap_margin from the wing's notch faces (more than the box side in the hinge gap
// swings at max_deflection_deg), so no flap cell reaches into the wing and the wing's cells next to its
// notch faces stay field cells with their wall. Across the part of each gap inside the box the grid has
// twice the wing lattice's cells across that gap (flaps.hinge_gap_cells, side_gap_cells), uniform: across a
// gap the wing keeps its field cells at its notch face and the flap grid its own at the flap, each with
// two fringe layers before its cells inside the other body (zero orphans, no fringe defects; tested).
// Patches: "flap" (the flap's whole surface, a wall) and "overset" (the six sides of the box: the
// component's outer boundary, BoundaryKind::overset).
// Levels: coarse / medium / fine double the cells per direction; wall_spacing halves per level.

#include <string>
#include <string_view>

#include "wingrock/fullorder/delta_wing_mesh.hpp"
#include "wingrock/fullorder/mesh.hpp"
#include "wingrock/fullorder/rigid_transform.hpp"

namespace wingrock::fullorder {

enum class FlapSide { port, starboard };
FlapSide parse_flap_side(std::string_view name);  // "port" | "starboard"; throws MeshError
const char* to_string(FlapSide side);

struct FlapMeshSpec {
  DeltaWingSpec wing;                 // its flaps must be enabled (their geometry is used); validated
  FlapSide side = FlapSide::starboard;
  MeshLevel level = MeshLevel::coarse;
  double wall_spacing = 0.00025;      // m, first cell height on the flap's upper and lower faces at coarse; (0, t / 10)
  double gap_margin = 0.0008;         // m, box side to the wing's notch faces; in (1.2 h0 sin(max_deflection), gap / 2)
  double downstream = 0.035;          // m, box aft of the trailing edge; in (0, 2 L)
  double vertical = 0.02;             // m, box half-height from the mid-plane; in (thickness at the hinge, 2 L)
  double max_deflection_deg = 7.0;    // |eta| the grid is made for (the box side in the hinge gap swings); [0, 45)
  std::string validate() const;       // empty when valid; else names the option and the violated constraint
};

// Half-thickness of the flap at x_f (flap frame, m): the wing's at the hinge, with its trailing-edge bevel.
double flap_half_thickness(const DeltaWingSpec& wing, double x_f);
// Exact wetted area of one flap (upper and lower faces with the bevel, leading-edge face, trailing-edge
// flat, the two side faces), m^2.
double flap_wetted_area(const DeltaWingSpec& wing);
// Flap frame -> wing mesh frame (at zero deflection).
RigidTransform flap_hinge_pose(const DeltaWingSpec& wing, FlapSide side);

// The flap grid in the flap frame. Throws MeshError naming the option for an invalid spec.
Mesh flap_mesh(const FlapMeshSpec& spec);
// The same grid placed in the wing frame by flap_hinge_pose (the reference placement of a flap component
// whose motion node rotates it about the hinge line, in the wing's frame).
Mesh flap_mesh_in_wing_frame(const FlapMeshSpec& spec);

}  // namespace wingrock::fullorder
