#pragma once
// RANS closures behind one small interface, chosen by name (OpenFOAM's RASModel pattern):
//   "sa"      Spalart-Allmaras as the NASA Turbulence Modeling Resource defines its "SA" (with the ft2
//             term, ct3 = 1.2, ct4 = 0.5; TurbulenceOptions::ft2 = false gives "SA-noft2"), S-tilde
//             limited by the cv2/cv3 form of Allmaras, Johnson & Spalart (ICCFD7-1902, 2012, note 1(c));
//             positivity by clipping nu_tilde at 0 after an under-relaxed update;
//   "sa_neg"  the negative SA of the same paper: for nu_tilde < 0 its own production, destruction and
//             diffusion (f_n) and mu_t = 0, so no clipping is needed.
// Formulas in spalart_allmaras.hpp. (k-omega SST, Menter 2003, plugs in here with two variables; plan in
// docs/verification/fullorder.md.)
//
// Coupling (loose, CFL3D/FUN3D style): the model reads the mean flow from the FlowResidual it was built
// for (primitive states and gradients of its last evaluate()), and hands mu_t back through
// FlowResidual::set_eddy_viscosity. The PseudoTimeSolver calls, per pseudo-time iteration after the
// mean-flow step: implicit_step(cfl), then update_eddy_viscosity(). The model's equations use the
// non-conservative incompressible form in nu_tilde (as CFL3D; at M = 0.2 the density variation is
// below 1 %): first-order upwind convection, diffusion with the face-gradient correction, sources at cell
// centres. Walls (no_slip_wall patches) nu_tilde = 0; far field / prescribed: nu_tilde_inf on inflow
// faces, upwind on outflow; symmetry and slip walls: zero gradient.

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wingrock/fullorder/flow_residual.hpp"

namespace wingrock::fullorder {

struct TurbulenceOptions {
  double farfield_viscosity_ratio = 3.0;  // nu_tilde_inf / nu_inf (TMR: 3 to 5)
  bool ft2 = true;                        // sa: TMR "SA" with the ft2 term; false = "SA-noft2"
  double cfl_factor = 1.0;                // turbulence CFL = cfl_factor * mean-flow CFL
  double max_relative_decrease = 0.8;     // sa: an update may lower nu_tilde by at most this fraction (then clip >= 0)
  int linear_max_iterations = 50;         // BiCGSTAB iterations of each implicit step
  double linear_tolerance = 1e-3;         // relative residual of each implicit step's linear solve
  std::string validate() const;           // empty when valid; names the option and the constraint
};

struct TurbulenceStep {
  double residual = 0.0;      // scaled L2 norm of the turbulence residual before the step (see residual_norm)
  int linear_iterations = 0;
};

class TurbulenceModel {
 public:
  virtual ~TurbulenceModel() = default;
  virtual std::string_view name() const = 0;
  virtual int num_variables() const = 0;
  virtual std::vector<std::string> variable_names() const = 0;  // {"nu_tilde"} (m^2/s) for SA
  // The transported variables, cell-major: state()[c * num_variables() + k].
  virtual std::span<double> state() = 0;
  virtual std::span<const double> state() const = 0;
  virtual std::span<const double> eddy_viscosity() const = 0;  // mu_t per cell, Pa s
  virtual std::span<const double> wall_distance() const = 0;   // per cell, m
  // The far-field value in every cell (a fresh start).
  virtual void set_free_stream_state() = 0;
  // mu_t from state() at the mean flow of the FlowResidual's last evaluate(), passed to the FlowResidual.
  virtual void update_eddy_viscosity() = 0;
  // L2 norm of the integrated residual over every cell, divided by nu_tilde_inf c_inf (1 m^2), at the mean
  // flow of the FlowResidual's last evaluate().
  virtual double residual_norm() = 0;
  // One backward-Euler step, (V/dtau + dR/dnu) dnu = -R, local dtau from cfl (times cfl_factor) and the
  // model's own convective + diffusive spectral radius; updates state() (not mu_t). Throws
  // std::domain_error naming the cell if the update is not finite.
  virtual TurbulenceStep implicit_step(double cfl) = 0;
  // Dual time stepping (URANS): the physical-time term of the model's non-conservative equations,
  // residual_c += a_c state_c - s_c and a_c on the implicit diagonal (residual_norm and implicit_step).
  // Cell-major like state(); a_c in m^3/s (BDF2: 3 V^{n+1} / (2 dt)), s_c in the residual's units
  // (BDF2: V^{n+1} (4 nu^n - nu^{n-1}) / (2 dt)). Empty vectors = steady. Throws std::invalid_argument
  // for sizes other than state().size().
  virtual void set_time_term(std::vector<double> diagonal, std::vector<double> source) = 0;
  // After the mesh's nodes moved (Mesh::move_nodes, FlowResidual::update_geometry): rebuilds what the
  // model caches from the geometry: its gradient operator, and the wall distance when asked (rigid motion
  // of a mesh with its walls leaves the distances unchanged; a deforming mesh needs them recomputed).
  virtual void update_geometry(bool recompute_wall_distance) = 0;
};

// names: turbulence_model_names(); unknown -> std::invalid_argument listing them. `flow` must outlive the
// model; its no_slip_wall patches are the walls of the wall distance. Starts from the free-stream state
// and passes its mu_t to `flow`.
std::unique_ptr<TurbulenceModel> make_turbulence_model(std::string_view name, FlowResidual& flow,
                                                       const TurbulenceOptions& options = {});
std::vector<std::string> turbulence_model_names();

}  // namespace wingrock::fullorder
