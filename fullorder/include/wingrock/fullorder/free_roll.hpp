#pragma once
// FreeRoll: one rotational degree of freedom theta (rad) about a motion node's axis (the free-to-roll rig:
// the roll angle phi about body x, positive right wing down), driven by the flow,
//   I theta'' = M_aero(t) + M_ext(t, theta, theta') - k (theta - theta_s) - c theta' - M_c sign(theta'),
// I inertia (kg m^2), k an optional linear spring (N m/rad), c viscous bearing friction (N m s/rad), M_c
// Coulomb bearing friction (N m; seed 001: 3.5 N m), M_ext an optional callback (e.g. a motor).
//
// Time discretization: BDF2 on (theta, omega = theta'), BDF1 on the first step and on the step after any
// discontinuity (release from sticking, a stop), variable-step coefficients when dt changes. BDF2 because
// the flow is advanced by BDF2 dual time stepping on the same time levels: the moment M^{n+1} the flow
// returns belongs to the grid at theta^{n+1}, and both then carry the same O(dt^2) error and the same
// (L-stable) damping of unresolved modes; trapezoidal would need M at the half level.
//
// Each step the implicit equations are solved for omega^{n+1} with theta^{n+1} eliminated,
//   theta^{n+1} = (dt omega^{n+1} - a1 theta^n - a2 theta^{n-1}) / a0,
// and the aero moment held at the value supplied for this solve (the flow's). Coulomb friction is treated
// as the set-valued sign (maximal monotone): if the moment needed to hold omega^{n+1} = 0 is within +-M_c
// the body sticks (theta^{n+1} = theta^n, omega^{n+1} = 0) — so it stays at rest exactly under any moment
// below M_c — otherwise omega^{n+1} is the root with the friction opposing it (this assumes the step
// residual increases with omega: dM_ext/domega < I a0 / dt + c + k dt / a0). Near a turning point
// the scheme may hold the body for one step (a dwell of at most dt: phase error O(dt) per turning point,
// the turning-point angle to O(dt^2)). Stops (angle limits): when
// theta^{n+1} passes a limit it is set to the limit and omega^{n+1} = -e omega^{n+1} (restitution e in
// [0, 1], 0 = inelastic); the impact is located to within a step (first order at impacts) and its energy
// loss is booked in the energy account.
//
// Coupling with the flow, every physical step n -> n+1:
//   predict(dt)        theta^{n+1} guess from the moment extrapolated 2 M^n - M^{n-1} (M^n on the first
//                      step); the flow moves its grids to guess() and solves;
//   correct(M^{n+1})   re-solves the step with the flow's moment; returns |change of theta^{n+1}|;
//   loose coupling     one correct() per step, no flow re-solve (the flow's grid stays at the prediction);
//                      second order, but explicit in the moment: for a moment -k theta - c_a theta' it is
//                      stable only for w dt < 0.7635 (w^2 = k / I) and c_a dt / I < 0.4138;
//   strong coupling    flow solve + correct() repeated until the change < subiteration_tolerance or
//                      max_subiterations (subiteration_done() says when). The sub-iteration is a fixed
//                      point M_in -> theta(M_in) -> flow -> M_out; plain (M_in <- M_out) it converges only
//                      if |dM/dtheta| dt^2 / (a0^2 I) + |dM/dtheta'| dt / (a0 I) < 1 (light bodies, large
//                      steps, strong aerodynamic damping break it), so the input moment is relaxed,
//                      M_in <- M_in + w (M_out - M_in), w = initial_relaxation on the first correction and
//                      Aitken's dynamic w (for one degree of freedom: the secant method) after it;
//   commit()           accepts the step: shifts the history, books the energy.
// state()/restore() carry everything (history, moments, energy, the pending step) as doubles, so a
// resumed run reproduces the uninterrupted one bit for bit.
//
// Energy account (J), accumulated over committed steps by the trapezoidal rule in theta:
//   aero_work      sum 0.5 (M^{n+1} + M^n) (theta^{n+1} - theta^n)
//   external_work  the same for M_ext
//   friction_loss  sum c 0.5 (omega^{n+1} + omega^n) (theta^{n+1} - theta^n) + M_c |theta^{n+1} - theta^n|
//   impact_loss    kinetic energy removed at the stops
//   kinetic, spring  0.5 I omega^2, 0.5 k (theta - theta_s)^2 now (and at the start)
// balance = (kinetic + spring) - (kinetic0 + spring0) - (aero_work + external_work - friction_loss -
// impact_loss) is zero for the exact solution; the scheme closes it to its discretization error. Per-cycle
// figures are differences of two accounts (EnergyAccount::minus); the integrator also keeps them itself
// from one maximum of theta to the next (the committed rate turning from > 0 to <= 0): last_cycle().

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace wingrock::fullorder {

struct FreeRollOptions {
  double inertia = 0.0;              // kg m^2, > 0 (no default: the rig's value must be given)
  double viscous_friction = 0.0;     // N m s/rad, >= 0
  double coulomb_friction = 0.0;     // N m, >= 0 (seed 001: 3.5)
  double spring_stiffness = 0.0;     // N m/rad, >= 0 (0 = none; a balance or test spring)
  double spring_neutral = 0.0;       // rad, theta_s
  double angle_min = -std::numeric_limits<double>::infinity();  // rad, stop; min < max
  double angle_max = std::numeric_limits<double>::infinity();   // rad
  double restitution = 0.0;          // [0, 1], rebound at a stop: omega -> -e omega
  std::string coupling = "strong";   // "loose" | "strong"
  double subiteration_tolerance = 1e-8;  // rad, strong coupling: stop when |change of theta^{n+1}| < this
  int max_subiterations = 20;        // strong coupling: at most this many corrections per step (>= 1)
  std::string relaxation = "aitken";  // strong coupling: "aitken" (dynamic) | "constant" (initial_relaxation)
  double initial_relaxation = 1.0;    // (0, 1]: w of the first correction of a step (and every one if constant)

  // Empty when valid; otherwise names the option (under `key`, e.g. "motion.wing") and the constraint,
  // e.g. "motion.wing.inertia: free_roll needs inertia > 0 kg m^2 (got 0)".
  std::string validate(const std::string& key = "free_roll") const;
};

struct FreeRollInitial {
  double time = 0.0;   // s
  double theta = 0.0;  // rad
  double rate = 0.0;   // rad/s
  double aero_moment = 0.0;  // N m, M_aero at the initial state (the flow's; starts the extrapolation)
};

// theta, rate and acceleration of a degree of freedom at one time.
struct AngleState {
  double theta = 0.0;  // rad
  double rate = 0.0;   // rad/s
  double accel = 0.0;  // rad/s^2
};

struct EnergyAccount {
  double aero_work = 0.0;      // J
  double external_work = 0.0;  // J
  double friction_loss = 0.0;  // J, >= 0
  double impact_loss = 0.0;    // J, >= 0
  double kinetic = 0.0;        // J, now
  double spring = 0.0;         // J, now
  double time = 0.0;           // s, of "now"

  // Change of (kinetic + spring) minus the net work, over the interval from `earlier` to this account.
  double balance_since(const EnergyAccount& earlier) const;
  // Differences of the cumulative terms (kinetic/spring/time hold this account's values minus earlier's).
  EnergyAccount minus(const EnergyAccount& earlier) const;
};

class FreeRoll {
 public:
  // Throws std::invalid_argument with options.validate(key) when invalid, or when the initial angle lies
  // outside the limits.
  FreeRoll(const FreeRollOptions& options, const FreeRollInitial& initial, const std::string& key = "free_roll");

  // The flow's aero moment at the initial state (N m), when it is known only after construction (the
  // orchestration evaluates the initial flow first): starts the extrapolation and the energy account's
  // trapezoid and sets the initial acceleration / sticking. Throws std::logic_error after the first predict().
  void set_initial_aero_moment(double aero_moment);
  // Optional external moment M_ext(t, theta, rate) in N m, evaluated implicitly at t^{n+1}.
  void set_external_moment(std::function<double(double, double, double)> moment);

  // Starts step n -> n+1 of length dt (s, > 0) and returns the predicted theta^{n+1}. Throws
  // std::logic_error if the previous step was not committed.
  double predict(double dt);
  // Re-solves the pending step with the aero moment at t^{n+1} (N m) — as given (loose) or relaxed
  // (strong, see above); returns |change of theta^{n+1}|.
  double correct(double aero_moment);
  // Whether a step that has had `corrections` corrections, the last one changing theta by `change`, is done:
  // loose -> after one; strong -> change < tolerance or corrections >= max_subiterations.
  bool subiteration_done(double change, int corrections) const;
  // Accepts the pending step (with the last corrected moment; with the predicted one if never corrected).
  void commit();

  bool pending() const { return pending_; }
  // The current estimate of theta, rate, accel: at t^{n+1} while a step is pending, else at t^n.
  AngleState guess() const;
  double time() const;                       // s, of guess()
  AngleState committed() const;              // at t^n
  double committed_time() const { return t_; }
  long step() const { return step_; }        // committed steps
  bool stuck() const { return stuck_; }      // the last committed step ended stuck by Coulomb friction
  const EnergyAccount& energy() const { return energy_; }  // over committed steps, from the start
  const EnergyAccount& initial_energy() const { return energy0_; }
  // Cycles completed (maximum of theta to the next maximum) and the account over the last one: its
  // aero_work, friction_loss ... over the cycle, kinetic/spring changes, time = the period (s). Zeros
  // before the first completed cycle.
  int completed_cycles() const { return cycles_; }
  EnergyAccount last_cycle() const { return cycle_end_.minus(cycle_start_); }
  double last_cycle_balance() const { return cycle_end_.balance_since(cycle_start_); }
  double last_cycle_start_time() const { return cycle_start_.time; }  // s
  const FreeRollOptions& options() const { return options_; }

  std::vector<double> state() const;
  // Restores a state() of a FreeRoll with the same options; throws std::invalid_argument on a size
  // mismatch.
  void restore(const std::vector<double>& state);

 private:
  struct Solution {
    double theta, rate, accel, friction_sign;
    bool stuck, impact;
    double impact_loss;
  };
  Solution solve_step(double aero_moment) const;
  double kinetic(double rate) const;
  double spring(double theta) const;

  FreeRollOptions options_;
  std::function<double(double, double, double)> external_;
  // committed history
  double t_ = 0.0;
  double theta_ = 0.0, rate_ = 0.0, accel_ = 0.0;
  double theta_prev_ = 0.0, rate_prev_ = 0.0;
  double moment_ = 0.0, moment_prev_ = 0.0;  // aero moment at t^n, t^{n-1}
  double external_moment_ = 0.0;             // M_ext at t^n
  double dt_prev_ = 0.0;
  bool have_prev_ = false;   // BDF2 history available (false on the first step and after a discontinuity)
  bool have_moment_prev_ = false;
  bool stuck_ = false;
  long step_ = 0;
  // pending step
  bool pending_ = false;
  double dt_ = 0.0;
  double pending_moment_ = 0.0;  // the (relaxed) input moment of the pending solution
  int corrections_ = 0;          // of the pending step
  double residual_prev_ = 0.0;   // M_out - M_in of the previous correction (Aitken)
  double relaxation_prev_ = 1.0;
  Solution pending_solution_{};
  EnergyAccount energy_, energy0_;
  int cycles_ = 0;
  bool have_cycle_mark_ = false;             // a maximum of theta has been passed
  EnergyAccount cycle_mark_;                 // the account at the last maximum
  EnergyAccount cycle_start_, cycle_end_;    // the last completed cycle
};

}  // namespace wingrock::fullorder
