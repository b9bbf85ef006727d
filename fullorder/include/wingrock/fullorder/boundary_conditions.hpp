#pragma once
// Boundary conditions as pure kernels: from the interior state next to a boundary face, the ghost state
// the numerical flux is evaluated against and the face state the gradients see.
//   farfield      characteristic (Riemann-invariant) far field: normal-velocity invariants from outside
//                 and inside, entropy and tangential velocity from the upwind side; supersonic in/outflow
//                 take everything from outside/inside
//   slip_wall     inviscid wall: the ghost mirrors the velocity relative to the wall in the face plane, so
//                 no mass crosses the face; wall motion enters through wall_velocity
//   no_slip_wall  adiabatic viscous wall: ghost velocity 2 v_wall - u (the face velocity is the wall's)
//   symmetry      a slip wall at rest
//   prescribed    the whole outside state imposed on the face (Dirichlet; supersonic inflow, and the
//                 boundaries of manufactured-solution verification, where the viscous terms need data on
//                 every variable)
//   overset       the outer boundary of an overset component: its owner cells are receptors whose states
//                 the overset assembly interpolates from donors, so the face only needs a valid state:
//                 ghost = face = the interior state (zero gradient; no flux condition is imposed here)

#include <optional>
#include <string>
#include <string_view>

#include "wingrock/fullorder/gas.hpp"
#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

// empty: the two planes of a one-cell-thick 2-D mesh (OpenFOAM's "empty"). No flux crosses them and the
// gradients see the cell's mirror image; for a 2-D flow (no velocity along the planes' normal) the result
// is that of symmetry planes, whose fluxes cancel across each cell, without computing them. FlowResidual
// refuses empty faces that are not all normal to one axis, or a free stream with velocity along it.
enum class BoundaryKind { farfield, slip_wall, no_slip_wall, symmetry, prescribed, overset, empty };
std::string_view to_string(BoundaryKind kind);
std::optional<BoundaryKind> parse_boundary_kind(std::string_view name);  // the names above

struct BoundaryState {
  FlowVector ghost;  // primitive state outside the face, for the numerical flux
  FlowVector face;   // primitive state on the face, for gradients and surface data
};

// wi, w_inf primitive; n the outward unit normal; wall_velocity the face's velocity (moving meshes).
BoundaryState farfield_state(const FlowVector& wi, const FlowVector& w_inf, const Vec3& n, double vn_grid,
                             double gamma);
BoundaryState slip_wall_state(const FlowVector& wi, const Vec3& n, const Vec3& wall_velocity);
BoundaryState no_slip_wall_state(const FlowVector& wi, const Vec3& wall_velocity);

}  // namespace wingrock::fullorder
