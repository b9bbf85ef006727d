#pragma once
// Grid motion for the arbitrary Lagrangian-Eulerian (ALE) residual: face swept volumes and the face
// normal speeds that satisfy the discrete geometric conservation law (GCL) exactly.
//
// Swept volume. Between two node positions x^a, x^b (same topology) every node moves linearly in a
// pseudo-time s in [0, 1]. A face is the fan of triangles (face mean m, node i, node i+1) that Mesh's
// geometry uses (mesh.cpp, compute_geometry), and a cell's volume is the volume enclosed by those
// triangles; each triangle moving linearly sweeps
//   dV_tri = d_bar . (A(0) + 4 A(1/2) + A(1)) / 6,   d_bar = mean displacement of its three vertices,
// with A(s) its area vector (quadratic in s, so Simpson's rule is exact). The face's dV_f (m^3, positive
// when it moves along its area vector, out of its owner) is the sum over its triangles, and for every cell
//   V^b - V^a = sum_f (+-) dV_f   exactly (to round-off), rigid or deforming motion alike.
//
// Normal speeds (m/s, along the face's unit normal at t^{n+1}), constant time step dt:
//   BDF1:  vn_f |S_f^{n+1}| = dV_f(n -> n+1) / dt
//   BDF2:  vn_f |S_f^{n+1}| = (3/2 dV_f(n -> n+1) - 1/2 dV_f(n-1 -> n)) / dt
// so that sum_f vn_f |S_f^{n+1}| = (3 V^{n+1} - 4 V^n + V^{n-1}) / (2 dt) (BDF1: (V^{n+1} - V^n) / dt)
// holds to round-off in every cell: a uniform flow stays uniform on any moving mesh (Nkonga & Guillard
// 1994; Geuzaine, Grandmont & Farhat 2003).
//
// Boundary face velocities (m/s): the backward difference of the face centroid (BDF1 or BDF2, the same
// as the volumes) with its normal component replaced by vn_f, so a moving wall lets no mass through the
// face it sweeps (the wall velocity of FlowResidual::set_boundary_face_velocities).

#include <span>
#include <vector>

#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

// One volume per face (m^3), the faces of `mesh` (its topology only; its current nodes are not used)
// moving linearly from node positions `from` to `to`. Throws std::invalid_argument unless both have one
// position per node.
std::vector<double> face_swept_volumes(const Mesh& mesh, std::span<const Vec3> from, std::span<const Vec3> to);

// The face centroids of `mesh`'s faces at node positions `nodes` (the formula of Mesh's geometry).
std::vector<Vec3> face_centroids_at(const Mesh& mesh, std::span<const Vec3> nodes);

struct GridVelocities {
  std::vector<double> normal_speeds;              // per face, m/s (FlowResidual::set_face_normal_speeds)
  std::vector<Vec3> boundary_face_velocities;     // per boundary face (from num_interior_faces()), m/s
};

// Grid velocities of the step t^n -> t^{n+1} = t^n + dt. `mesh` must already be at t^{n+1} (its nodes
// are x^{n+1}; its face areas give |S^{n+1}|); `nodes_n` are x^n; `nodes_previous` x^{n-1} for BDF2 or
// empty for BDF1. Throws std::invalid_argument for dt <= 0 or a wrong number of positions, and
// std::domain_error naming the face if a face area at t^{n+1} is zero.
GridVelocities grid_velocities(const Mesh& mesh, std::span<const Vec3> nodes_n, std::span<const Vec3> nodes_previous,
                               double dt);

// The discrete GCL defect of each cell, m^3/s: sum_f (+-) vn_f |S_f| - (3 V^{n+1} - 4 V^n + V^{n-1}) / (2 dt)
// (BDF1 when volumes_previous is empty), with |S_f| and V^{n+1} from `mesh`. Zero to round-off for the
// speeds of grid_velocities; for tests and per-step diagnostics.
std::vector<double> gcl_defect(const Mesh& mesh, std::span<const double> normal_speeds, std::span<const double> volumes_n,
                               std::span<const double> volumes_previous, double dt);

}  // namespace wingrock::fullorder
