#pragma once
// OversetAssembly: the roles of the cells of a CompositeMesh at its current placement and the donor
// stencils of its receptors (chimera / overset grid assembly, as TIOGA or OpenFOAM's cellCellStencil).
//
// Roles (one per cell):
//   field     solved for;
//   receptor  fringe: its state is interpolated from donor cells of another component;
//   hole      not used: inside another component's wall, or covered by finer field cells of another
//             component and more than fringe_layers cells away from this component's field cells; its
//             state is left at its last value (it must stay physical: the residual is evaluated on it);
//   orphan    a receptor without a valid donor, handled by the orphan rule (below) and reported.
//
// Algorithm (assemble()):
//   1. donor search: for each cell centre x and each component B allowed to donate to the cell's
//      component, the cell of B containing x. Searched in B's reference frame (x_ref = T_B^-1 x): one
//      nanoflann kd-tree over B's reference cell centroids, built once in the constructor (rigid motion
//      never changes it) gives the nearest centroids; containment is tested against the cell's reference
//      face planes ((x - x_f) . S_f <= tol |S_f| h for every face); if none of the candidates contains x,
//      a walk across the most violated face continues from the nearest one (exits through a boundary
//      face mean "outside B").
//   2. explicit hole cutting (wall_hole_cutting): a cell whose centre is inside the closed wall surface
//      (slip_wall / no_slip_wall patches) of another component is a hole (ray casting against the wall
//      faces, in that component's frame).
//   3. forced receptors: the cells within fringe_layers face layers of a BoundaryKind::overset patch (the
//      outer boundary of a near-body component) are receptors whatever their size.
//   4. implicit hole cutting (implicit_hole_cutting, "the finer cell wins"): a cell is covered when its
//      centre lies in a cell of another component with a smaller volume (each component's volumes times
//      its resolution scale) that is not a forced receptor nor a hole; covered cells are not field cells.
//   5. fringe: the non-field cells within fringe_layers face layers of a field cell are receptors, the
//      other non-field cells holes. A receptor's donor is the smallest containing cell among the allowed
//      components that is a field cell (or a receptor when allow_receptor_donors). When a receptor's only
//      containing cell is a covered cell, that cell is made a field cell again (the overlap grows) and
//      step 5 repeats, so donors are field cells wherever the grids overlap enough.
//   6. stencil: "least_squares" — a linear least-squares fit over the donor and its face neighbours that
//      are valid donors, evaluated at the receptor centre: weights w_j with sum_j w_j u_j exact for linear
//      fields (second order); "quadratic_least_squares" — a quadratic fit over the donor and two rings of
//      face neighbours, exact for quadratic fields (third order; where it is not determined or its
//      quality is below min_donor_quality the linear fit over the same cells is used, counted by
//      quadratic_stencils); "donor_cell" — the donor's value (first order; for comparison).
//      Donor quality = 1 / sum_j |w_j| (1 for a convex combination); a stencil below min_donor_quality
//      falls back to the donor cell alone and is counted in low_quality_stencils.
//   7. orphans: a receptor without a valid containing donor gets the nearest valid donor cell of an
//      allowed component (by centre distance) as a one-cell stencil, role orphan, counted and located in
//      the statistics; orphan_rule "error" throws OversetError instead. A forced receptor (outer boundary
//      of a component) that lies in no other component at all throws OversetError: "a component lies
//      (partly) outside the background: component 'wing' cell 123 at (x, y, z) has no donor and is not
//      inside any other component".
//
// Fringe layers are counted through faces (the face-based gradient stencil of the residual).
// All positions in the background frame (m); cells are composite (global) indices.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/fullorder/composite_mesh.hpp"
#include "wingrock/fullorder/flow_residual.hpp"
#include "wingrock/fullorder/pseudo_time_solver.hpp"

namespace wingrock::fullorder {

class OversetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CellRole : std::uint8_t { field = 0, receptor = 1, hole = 2, orphan = 3 };
const char* to_string(CellRole role);

// Which components may donate to one component (by name); components not listed take donors from
// every other component.
struct DonorRule {
  std::string receptor_component;
  std::vector<std::string> donor_components;
};

std::vector<std::string> overset_interpolation_names();  // "least_squares", "donor_cell"

// The weight of one component in "the finer cell wins" (step 4): its cell volumes are multiplied by
// `scale` in the comparison (scale 1/8: as if twice as fine in every direction), so a near-body grid
// can keep the region it resolves although its outer cells are coarser than the background's — a
// user-set cell resolution as TIOGA's. The donor choice (smallest containing cell) is unchanged.
struct ResolutionScale {
  std::string component;
  double scale = 1.0;  // > 0
};

struct OversetOptions {
  int fringe_layers = 2;                        // face layers of receptors around field cells; >= 2
  std::string interpolation = "least_squares";  // overset_interpolation_names()
  bool implicit_hole_cutting = true;            // the finer cell wins (step 4)
  bool wall_hole_cutting = true;                // cells inside another component's walls are holes (step 2)
  double min_donor_quality = 0.1;               // 1 / sum |w| below this: donor-cell fallback; in (0, 1]
  bool allow_receptor_donors = false;           // receptors may donate (else only field cells)
  std::string orphan_rule = "nearest_donor";    // "nearest_donor" | "error"
  int search_candidates = 8;                    // nearest centroids tested for containment; in [1, 64]
  int max_walk_steps = 500;                     // face walk after the candidates; >= 0
  double containment_tolerance = 1e-9;          // relative to the cell size, for points on a face; >= 0
  std::vector<DonorRule> donor_rules;
  std::vector<ResolutionScale> resolution_scales;  // components not listed: 1
  std::string validate() const;  // empty when valid; else names the option and the violated constraint
};

struct OrphanLocation {
  Index cell = 0;          // composite index
  std::string component;
  Vec3 centroid{};         // m, background frame
};

struct OversetStatistics {
  Index field_cells = 0, receptor_cells = 0, hole_cells = 0, orphan_cells = 0;
  std::vector<OrphanLocation> orphans;
  double min_donor_quality = 1.0;  // over all receptor stencils (1 / sum |w|)
  Index low_quality_stencils = 0;  // fell back to the donor cell (quality < min_donor_quality)
  Index quadratic_stencils = 0;    // quadratic_least_squares: receptors whose stencil is the quadratic fit
  Index uncovered_cells = 0;       // covered cells made field again to give receptors a field donor (step 5)
  Index fringe_defects = 0;        // field cells with a hole as face neighbour (a wall hole no fringe covers)
  double assembly_seconds = 0.0;   // wall time of the last assemble()
};

// Receptor stencils as data (CSR): receptor k is cell receptors[k]; its donors donor_cells[offsets[k] ..
// offsets[k+1]) with weights; donor_component[k] the component of the donors. Orphans are included.
struct DonorStencils {
  std::vector<Index> receptors;
  std::vector<Index> offsets{0};
  std::vector<Index> donor_cells;
  std::vector<double> weights;
  std::vector<std::size_t> donor_component;
  std::vector<double> quality;  // per receptor
};

// The global conservation error of an overset solution, per equation (mass, x/y/z momentum, energy):
//   E = ( sum_{field cells c} R_c  -  sum_{physical boundary faces f of field cells} F_f |S_f| )
//       / (rho_inf |V_inf| A_ref)   for mass,
// and the same over rho_inf |V_inf|^2 A_ref (momentum) and rho_inf |V_inf| H_inf A_ref (energy),
// with R_c the residual of the last FlowResidual::evaluate (net flux out of c) and F_f |S_f| the face
// flux out of the domain. Interior faces between field cells cancel, so E is the net flux out of the field
// region through its faces with non-field cells: the mass (energy) the interpolation creates or destroys.
// On a single grid (no receptors) E = 0 to round-off; at a converged steady overset state E equals minus
// the net flux through the physical boundaries. Physical boundary = every patch not BoundaryKind::overset.
struct ConservationError {
  FlowVector relative{};  // E per equation, dimensionless
  double mass() const { return relative[0]; }
  double energy() const { return relative[4]; }
};
ConservationError overset_conservation_error(const FlowResidual& residual, std::span<const FlowVector> cell_residuals,
                                             std::span<const CellRole> roles, double reference_area);

class OversetAssembly {
 public:
  // `composite` must outlive the assembly. `boundaries` are the conditions the FlowResidual gets (one per
  // patch of composite.mesh()): walls (slip_wall, no_slip_wall) for hole cutting, overset patches for the
  // forced receptors. Builds the per-component kd-trees and the reference wall surfaces. Throws
  // std::invalid_argument for invalid options or an unknown component in donor_rules, naming it.
  OversetAssembly(const CompositeMesh& composite, std::vector<PatchBoundary> boundaries, OversetOptions options = {});
  ~OversetAssembly();
  OversetAssembly(const OversetAssembly&) = delete;
  OversetAssembly& operator=(const OversetAssembly&) = delete;

  // Assigns roles and stencils at the composite's current placement (call after every move). Cells that
  // were holes and are no longer are listed in revived_cells() with a stencil (initialise_revived).
  void assemble();

  std::span<const CellRole> roles() const { return roles_; }
  const DonorStencils& stencils() const { return stencils_; }
  const OversetStatistics& statistics() const { return statistics_; }
  const OversetOptions& options() const { return options_; }

  // Sets every receptor and orphan from its donors (one pass: donors are not receptors unless allowed).
  // conservative: one FlowVector per cell. An interpolated state with non-positive density or pressure
  // is replaced by the first donor's state.
  void interpolate(std::span<FlowVector> conservative) const;
  // The same for per-cell arrays of `stride` values, cell-major (turbulence states); values.size() =
  // stride * cells.
  void interpolate(std::span<double> values, std::size_t stride) const;

  // Cells that were holes before the last assemble() and are receptors or field now, and the states to
  // start them from: each is set from the containing field cell of another component (or left unchanged
  // when there is none).
  std::span<const Index> revived_cells() const { return revived_; }
  void initialise_revived(std::span<FlowVector> conservative) const;

  // For PseudoTimeSolver::set_constraint: receptors, holes and orphans fixed; apply() interpolates the
  // receptors and orphans (flow and turbulence) and leaves holes alone. Refers to this assembly: take a
  // new constraint after every assemble().
  CellConstraint constraint() const;

  // Debug output for write_cgns_solution: "OversetRole" (0 field, 1 receptor, 2 hole, 3 orphan),
  // "OversetComponent", "OversetDonorComponent" and "OversetDonorCell" (first donor, composite index;
  // -1 for field and hole cells), "OversetDonorQuality" (1 for field and holes).
  std::vector<CellField> debug_fields() const;

 private:
  struct Search;
  const CompositeMesh& composite_;
  std::vector<PatchBoundary> boundaries_;
  OversetOptions options_;
  std::unique_ptr<Search> search_;
  std::vector<CellRole> roles_;
  DonorStencils stencils_;
  OversetStatistics statistics_;
  std::vector<Index> revived_;
  DonorStencils revived_stencils_;
};

}  // namespace wingrock::fullorder
