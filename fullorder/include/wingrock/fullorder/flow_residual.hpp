#pragma once
//   R_c(U) = sum over the faces of c of  F(W_L, W_R, n_f, vn_f) |S_f|     (out of c),  dU_c/dt = -R_c / V_c,
// with second-order MUSCL reconstruction of primitive variables (least-squares gradients, Venkatakrishnan
// limiter) or first order. Boundary cells stay second order: a first gradient pass without the boundary
// faces (symmetry planes excepted) extrapolates the interior state to each boundary face, the boundary
// condition turns it into the face state, and the final gradients use those face states; a convective flux chosen by name, and boundary conditions per patch.
// Face normal speeds vn_f (moving meshes, issue 5) default to zero.
//
// Parallel: face fluxes in an OpenMP face loop into a face array, then a race-free gather per cell.
// Holds a reference to the mesh, which must outlive it.

#include <span>
#include <string>
#include <vector>

#include "wingrock/fullorder/boundary_conditions.hpp"
#include "wingrock/fullorder/boundary_face_gradients.hpp"
#include "wingrock/fullorder/convective_flux.hpp"
#include "wingrock/fullorder/gas.hpp"
#include "wingrock/fullorder/gradients.hpp"
#include "wingrock/fullorder/mesh.hpp"

namespace wingrock::fullorder {

struct PatchBoundary {
  std::string patch;
  BoundaryKind kind = BoundaryKind::farfield;
  Vec3 wall_velocity{0.0, 0.0, 0.0};  // m/s, for walls
};

// navier_stokes with an eddy viscosity set (set_eddy_viscosity) is RANS.
enum class FlowModel { euler, navier_stokes };

struct SpatialOptions {
  FlowModel model = FlowModel::euler;  // navier_stokes adds the laminar viscous fluxes (viscous_flux.hpp)
  std::string flux = "roe";  // convective_flux_names()
  ConvectiveFluxOptions flux_options;
  int order = 2;             // 1 or 2
  bool limiter = true;       // Venkatakrishnan (second order only)
  double limiter_k = 5.0;
  GradientStencil gradient_stencil = GradientStencil::face;  // vertex: every cell sharing a node
  // Navier-Stokes, interior faces: "average" (the two cell gradients averaged plus the correction along the
  // centre-to-centre line, face values the average of the two cells: O(h) at the face centroid where it
  // is off that line, i.e. on tetrahedra and prisms) or "quadratic_fit" (InteriorFaceGradients: value and
  // gradient at the face centroid by a face-centred quadratic least-squares fit, O(h^2); faces without a
  // usable fit keep "average"). viscous_face_gradient_names().
  std::string viscous_face_gradient = "average";
  // Cell gradients (MUSCL reconstruction, viscous "average" faces, limiter, turbulence model): "linear"
  // (LeastSquaresGradients: O(h) where the stencil is not symmetric about the centre, e.g. the vertex
  // stencil of tetrahedra) or "quadratic_fit" (CellQuadraticGradients, O(h^2); cells without a usable fit
  // keep the linear gradient). cell_gradient_names().
  std::string cell_gradient = "linear";
  std::string validate() const;
};

const std::vector<std::string>& viscous_face_gradient_names();
const std::vector<std::string>& cell_gradient_names();

class FlowResidual {
 public:
  // Every patch of the mesh needs exactly one entry in `boundaries`; throws std::invalid_argument naming
  // a patch without a condition or a condition for an unknown patch.
  FlowResidual(const Mesh& mesh, const Gas& gas, const FlowVector& free_stream, std::vector<PatchBoundary> boundaries,
               const SpatialOptions& options);

  // conservative: one state per cell; residual: one vector per cell (overwritten).
  // Throws std::domain_error naming the cell if a state has non-positive density or pressure.
  void evaluate(std::span<const FlowVector> conservative, std::span<FlowVector> residual);
  // The first part of evaluate() alone: the primitive states, boundary-face states and gradients of
  // `conservative` (what primitive(), boundary_face_states() and gradients() return, and what a
  // turbulence model reads), without the fluxes. Throws as evaluate() does.
  void update_state(std::span<const FlowVector> conservative);

  // Convective spectral radius per cell, sum over faces of (|q_f| + c_f) |S_f| (for local time steps),
  // from the primitive states of the last evaluate().
  void spectral_radii(std::span<double> out) const;

  // Adds the Jacobian of the first-order residual, dR1/dU, at the primitive states of the last evaluate()
  // to `jacobian` (pattern of the mesh): per face the derivatives of the scheme's own numerical flux with
  // respect to both cell states, boundary conditions included (forward differences).
  void add_jacobian(class BlockSparseMatrix& jacobian) const;

  // RANS: the eddy viscosity per cell (Pa s; empty = laminar), used in the viscous fluxes
  // (mu + mu_t, k = cp (mu / Pr + mu_t / Pr_t); face value the average of the two cells, mu_t = 0 on
  // walls, the owner's value on other boundary faces), the viscous spectral radius and the thin-layer
  // viscous Jacobian. Set by the TurbulenceModel; frozen during a mean-flow step.
  void set_eddy_viscosity(std::span<const double> mu_t);
  std::span<const double> eddy_viscosity() const { return mu_t_; }

  void set_face_normal_speeds(std::vector<double> vn);  // one per face, m/s along the face normal
  // Moving meshes: the velocity of every boundary face (one per boundary face, in face order from
  // num_interior_faces(), m/s), e.g. grid_velocities() of grid_motion.hpp. When set, no-slip walls,
  // slip walls and symmetry planes take the wall velocity of each face from here instead of
  // PatchBoundary::wall_velocity (its normal component should equal the face's normal speed, so no mass
  // crosses a moving wall). Empty = PatchBoundary::wall_velocity (symmetry at rest).
  void set_boundary_face_velocities(std::vector<Vec3> velocities);
  std::span<const Vec3> boundary_face_velocities() const { return boundary_velocity_; }
  // After the mesh's nodes moved (Mesh::move_nodes): recomputes what the residual caches from the
  // geometry (unit normals, face areas, least-squares gradient operators). Face speeds are kept.
  void update_geometry();
  // A non-uniform far field: the outside state of every far-field face (one per boundary face, in face
  // order from num_interior_faces(); entries of other patches unused). Empty = the free stream everywhere.
  void set_farfield_states(std::vector<FlowVector> outside);

  const Mesh& mesh() const { return mesh_; }
  const Gas& gas() const { return gas_; }
  const FlowVector& free_stream() const { return free_stream_; }
  std::span<const FlowVector> primitive() const { return w_; }
  std::span<const FlowVector> boundary_face_states() const { return boundary_face_; }
  // The numerical flux through every face of the last evaluate(), integrated over the face (F |S|, out of
  // the owner; viscous part included): the overset conservation error sums those of physical boundaries.
  std::span<const FlowVector> face_fluxes() const { return face_flux_; }
  // Cell gradients of the primitive variables of the last evaluate() (valid for second order or
  // navier_stokes; the turbulence model takes the vorticity from them).
  std::span<const FlowGradient> gradients() const { return grad_; }
  std::span<const Vec3> unit_normals() const { return unit_normal_; }  // per face
  std::span<const double> face_areas() const { return face_area_; }    // per face, m^2
  std::span<const double> face_normal_speeds() const { return vn_; }  // per face, m/s
  const SpatialOptions& options() const { return options_; }
  const PatchBoundary& boundary_of_face(Index face) const {  // a boundary face's condition
    return boundary_of_patch_[static_cast<std::size_t>(patch_of_face_[static_cast<std::size_t>(face - mesh_.num_interior_faces())])];
  }
  const std::vector<PatchBoundary>& boundary_of_patch() const { return boundary_of_patch_; }  // by patch index

 private:
  const Mesh& mesh_;
  Gas gas_;
  FlowVector free_stream_;
  SpatialOptions options_;
  std::vector<PatchBoundary> boundary_of_patch_;  // by patch index
  std::vector<int> patch_of_face_;                // per boundary face
  std::unique_ptr<ConvectiveFlux> flux_;
  LeastSquaresGradients gradients_;          // every boundary face
  LeastSquaresGradients interior_gradients_;  // symmetry faces only (first pass)
  BoundaryFaceGradients face_gradients_;      // Navier-Stokes: face gradients at prescribed faces
  InteriorFaceGradients interior_face_gradients_;  // Navier-Stokes with viscous_face_gradient = quadratic_fit
  CellQuadraticGradients cell_quadratic_;          // cell_gradient = quadratic_fit
  void build_fit_operators();  // face_gradients_, interior_face_gradients_, cell_quadratic_ from the geometry
  VenkatakrishnanLimiter limiter_;
  std::vector<Vec3> unit_normal_;
  std::vector<double> face_area_;
  std::vector<double> vn_;
  std::vector<FlowVector> farfield_outside_;  // per boundary face, or empty
  std::vector<Vec3> boundary_velocity_;        // per boundary face, or empty
  std::vector<double> mu_t_;                  // per cell, or empty (laminar)
  const FlowVector& outside_state(std::size_t boundary_face) const;
  const Vec3* face_velocity(std::size_t boundary_face) const {  // boundary_velocity_ entry or null
    return boundary_velocity_.empty() ? nullptr : &boundary_velocity_[boundary_face];
  }
  void cache_face_geometry();  // unit_normal_, face_area_, centre_direction_, inverse_centre_distance_
  std::vector<Vec3> centre_direction_;           // per face: unit vector owner centre -> neighbour centre or face centroid
  std::vector<double> inverse_centre_distance_;  // per face: 1 / that distance
  void check_empty_faces() const;  // throws std::invalid_argument (see BoundaryKind::empty)
  std::vector<char> empty_face_;   // per boundary face: 1 on empty (2-D) planes, which carry no flux
  double face_eddy_viscosity(Index face) const;  // mu_t on a face (0 when laminar and on walls)  // farfield_outside_ or the free stream
  // work arrays
  std::vector<FlowVector> w_, boundary_face_, face_flux_, psi_;
  std::vector<FlowGradient> grad_;
};

}  // namespace wingrock::fullorder
