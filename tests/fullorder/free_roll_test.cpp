// FreeRoll (free_roll.hpp) against exact solutions of the rig equation I theta'' = M:
//  (a) free decay of a spring-damper, the spring moment -k theta supplied as the "aerodynamic" moment
//      through predict/correct exactly as the flow supplies it (evaluated at the predicted / corrected
//      angle): the damped-oscillator solution, observed order ~2 for strong and for loose coupling;
//  (b) Coulomb friction only (with a spring): the piecewise-exact solution, turning-point amplitude falling
//      by 2 M_c / k per half cycle (4 M_c / k per cycle) and sticking at the first turning point inside
//      +-M_c / k; at rest under a moment below M_c the body does not move at all;
//  (c) energy account per cycle: aero work and friction loss against the exact solution's, the balance
//      closing to the discretization error (falling ~ dt^2);
//  plus stops, the implicit external moment, variable steps, checkpoint resume bit for bit, validation.
#include "wingrock/fullorder/free_roll.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace wingrock::fullorder {
namespace {

constexpr double kPi = std::numbers::pi;

// The spring-damper of (a): I = 1 kg m^2, natural frequency 1 Hz, damping ratio 0.05, released at rest.
struct Oscillator {
  double inertia = 1.0;
  double stiffness = 4 * kPi * kPi;
  double zeta = 0.05;
  double theta0 = 0.1;
  double damping() const { return 2 * zeta * std::sqrt(stiffness * inertia); }
  double wn() const { return std::sqrt(stiffness / inertia); }
  double wd() const { return wn() * std::sqrt(1 - zeta * zeta); }
  double theta(double t) const {
    const double s = zeta * wn();
    return std::exp(-s * t) * theta0 * (std::cos(wd() * t) + s / wd() * std::sin(wd() * t));
  }
  double rate(double t) const {  // theta' = -theta0 wn^2 / wd e^{-s t} sin(wd t)
    return -theta0 * wn() * wn() / wd() * std::exp(-zeta * wn() * t) * std::sin(wd() * t);
  }
};

// One physical step with the moment `moment(theta)` supplied through the coupling interface.
void coupled_step(FreeRoll& roll, double dt, const std::function<double(double)>& moment) {
  roll.predict(dt);
  for (int corrections = 1;; ++corrections) {
    const double change = roll.correct(moment(roll.guess().theta));
    if (roll.subiteration_done(change, corrections)) break;
  }
  roll.commit();
}

// Max |theta - exact| over [0, 2 s] of the spring-damper with `steps` steps: the spring always through the
// coupling; the damper as bearing friction (an option) or also through the coupling (an aerodynamic
// damping -c theta' evaluated at the predicted / corrected rate, as the flow's moment would depend on it).
double decay_error(const std::string& coupling, int steps, bool coupled_damping) {
  const Oscillator o;
  FreeRollOptions options;
  options.inertia = o.inertia;
  options.viscous_friction = coupled_damping ? 0.0 : o.damping();
  options.coupling = coupling;
  options.subiteration_tolerance = 1e-13;
  FreeRoll roll(options, {0.0, o.theta0, 0.0, -o.stiffness * o.theta0});
  const double dt = 2.0 / steps;
  const double c = coupled_damping ? o.damping() : 0.0;
  double error = 0.0;
  for (int n = 1; n <= steps; ++n) {
    roll.predict(dt);
    for (int corrections = 1;; ++corrections) {
      const AngleState g = roll.guess();
      if (roll.subiteration_done(roll.correct(-o.stiffness * g.theta - c * g.rate), corrections)) break;
    }
    roll.commit();
    error = std::max(error, std::abs(roll.committed().theta - o.theta(n * dt)));
  }
  return error;
}

TEST(FreeRoll, SpringDamperDecayConvergesAtSecondOrder) {
  for (const char* coupling : {"strong", "loose"}) for (bool coupled_damping : {false, true}) {
    std::vector<double> errors;
    for (int steps : {200, 400, 800, 1600}) errors.push_back(decay_error(coupling, steps, coupled_damping));
    for (std::size_t i = 1; i < errors.size(); ++i) {
      const double order = std::log2(errors[i - 1] / errors[i]);
      std::printf("%s coupling, damping %s: steps %d error %.3e order %.3f\n", coupling,
                  coupled_damping ? "coupled" : "bearing", 200 << i, errors[i], order);
      // BDF2 (one BDF1 start step): order 2 within 0.1 on these resolved steps (20-160 per period).
      EXPECT_NEAR(order, 2.0, 0.1) << coupling << " refinement " << i;
    }
    // Magnitude: the BDF2 phase error ~ (2/3 ... 1) (w dt)^2 w t theta0 / 12-ish; 1600 steps: below 1e-4 rad.
    EXPECT_LT(errors.back(), 1e-4) << coupling;
  }
}

// Turning points (rate changes sign or the body sticks) of the Coulomb oscillator and its final state.
struct CoulombRun {
  std::vector<double> turning_angles;
  double final_theta = 0.0;
  double stuck_time = -1.0;
  bool moved_after_sticking = false;
  double friction_loss = 0.0;  // J, whole run
  double balance = 0.0;        // J, whole run
};

CoulombRun coulomb_run(int steps_per_second) {
  FreeRollOptions options;
  options.inertia = 1.0;
  options.spring_stiffness = 4 * kPi * kPi;
  options.coulomb_friction = 0.05 * options.spring_stiffness;  // delta = M_c / k = 0.05 rad
  FreeRoll roll(options, {0.0, 0.53, 0.0, 0.0});
  const double dt = 1.0 / steps_per_second;
  CoulombRun run;
  double previous_rate = 0.0, extreme = 0.53;
  for (int n = 1; n <= 4 * steps_per_second; ++n) {
    coupled_step(roll, dt, [](double) { return 0.0; });
    const AngleState s = roll.committed();
    if (run.stuck_time >= 0.0) {
      if (s.theta != run.final_theta || s.rate != 0.0) run.moved_after_sticking = true;
      continue;
    }
    if (std::abs(s.theta) > std::abs(extreme) || (s.theta > 0) != (extreme > 0)) extreme = s.theta;
    const bool reversal = previous_rate != 0.0 && (s.rate == 0.0 || (s.rate > 0) != (previous_rate > 0));
    if (reversal) run.turning_angles.push_back(extreme);
    if (roll.stuck() && std::abs(s.theta) < 0.05 && previous_rate == 0.0) {
      run.stuck_time = n * dt;  // at rest for two steps in a row inside the band: stuck for good
      run.final_theta = s.theta;
    }
    if (s.rate != 0.0) extreme = s.theta;  // restart the search for the next extreme after the turn
    previous_rate = s.rate;
  }
  run.friction_loss = roll.energy().friction_loss;
  run.balance = roll.energy().balance_since(roll.initial_energy());
  return run;
}

TEST(FreeRoll, CoulombFrictionDecaysLinearlyAndSticks) {
  // Exact: oscillation about +-delta, turning points 0.53 -> -0.43 -> 0.33 -> -0.23 -> 0.13 -> -0.03, where
  // |theta| < delta = 0.05: stuck at -0.03 rad after 5 half periods (2.5 s).
  const std::vector<double> exact{-0.43, 0.33, -0.23, 0.13, -0.03};
  for (int rate : {1000, 2000, 4000}) {
    const CoulombRun run = coulomb_run(rate);
    ASSERT_GE(run.turning_angles.size(), exact.size()) << rate;
    double worst = 0.0;
    for (std::size_t i = 0; i < exact.size(); ++i) worst = std::max(worst, std::abs(run.turning_angles[i] - exact[i]));
    std::printf("Coulomb, %d steps/s: worst turning-point error %.3e rad, stuck at %.6f rad at t = %.4f s\n", rate,
                worst, run.final_theta, run.stuck_time);
    // Turning angles are second order (measured 2.6e-5, 6.5e-6, 1.6e-6 rad at 1000, 2000, 4000 steps/s; a
    // dwell of one step at a turn costs O(dt^2) in angle): bound 1e-4 rad (1000 / rate)^2, ~4x margin.
    const double bound = 1e-4 * std::pow(1000.0 / rate, 2);
    EXPECT_LT(worst, bound) << rate;
    EXPECT_NEAR(run.final_theta, -0.03, bound) << rate;
    // Time of sticking: within 5 steps (the detection above needs two steps at rest; measured 4).
    EXPECT_NEAR(run.stuck_time, 2.5, 5.0 / rate) << rate;
    EXPECT_FALSE(run.moved_after_sticking) << rate;
    // Energy: the spring energy lost, 1/2 k (0.53^2 - 0.03^2), is all dissipated by M_c |dtheta| (exact:
    // M_c times the path length 0.96 + 0.76 + 0.56 + 0.36 + 0.16 = 2.8 rad); measured relative errors 7e-5,
    // 2e-5, 4e-6: tolerance 1e-3 (1000 / rate)^2 relative.
    const double k = 4 * kPi * kPi, exact_loss = 0.5 * k * (0.53 * 0.53 - 0.03 * 0.03);
    std::printf("  friction loss %.6f J (exact %.6f), balance %.2e J\n", run.friction_loss, exact_loss, run.balance);
    EXPECT_NEAR(run.friction_loss, exact_loss, 1e-3 * exact_loss * std::pow(1000.0 / rate, 2));
    EXPECT_LT(std::abs(run.balance), 1e-3 * exact_loss * std::pow(1000.0 / rate, 2));
  }
}

// The Coulomb oscillator with its spring supplied through the coupling (strong, Aitken) must follow the run
// with the spring as an option (monolithic) through every turn and the sticking: reference the monolithic
// run, tolerance 1e-12 rad (sub-iteration tolerance 1e-13 rad; measured 1e-14).
TEST(FreeRoll, CoulombFrictionWithTheSpringThroughTheCouplingMatchesMonolithic) {
  const double k = 4 * kPi * kPi;
  FreeRollOptions monolithic_options;
  monolithic_options.inertia = 1.0;
  monolithic_options.spring_stiffness = k;
  monolithic_options.coulomb_friction = 0.05 * k;
  FreeRollOptions coupled_options = monolithic_options;
  coupled_options.spring_stiffness = 0.0;
  coupled_options.subiteration_tolerance = 1e-13;
  FreeRoll monolithic(monolithic_options, {0.0, 0.53, 0.0, 0.0});
  FreeRoll coupled(coupled_options, {0.0, 0.53, 0.0, -k * 0.53});
  double worst = 0.0;
  for (int n = 0; n < 4000; ++n) {
    coupled_step(monolithic, 1e-3, [](double) { return 0.0; });
    coupled_step(coupled, 1e-3, [&](double theta) { return -k * theta; });
    worst = std::max(worst, std::abs(monolithic.committed().theta - coupled.committed().theta));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_TRUE(coupled.stuck());
  EXPECT_EQ(coupled.committed().rate, 0.0);
}

TEST(FreeRoll, AtRestUnderAMomentBelowCoulombFrictionAndBreakaway) {
  FreeRollOptions options;
  options.inertia = 0.05;          // kg m^2
  options.coulomb_friction = 3.5;  // N m, seed 001's bearing
  FreeRoll roll(options, {0.0, 0.2, 0.0, 5.0});
  EXPECT_FALSE(roll.stuck());
  EXPECT_NEAR(roll.committed().accel, 1.5 / 0.05, 1e-12);
  roll.set_initial_aero_moment(3.0);  // the flow's initial moment, known after construction
  EXPECT_TRUE(roll.stuck());
  EXPECT_EQ(roll.committed().accel, 0.0);
  for (int n = 0; n < 100; ++n) coupled_step(roll, 1e-3, [](double) { return 3.0; });
  EXPECT_EQ(roll.committed().theta, 0.2);  // not a bit of creep
  EXPECT_EQ(roll.committed().rate, 0.0);
  EXPECT_EQ(roll.energy().friction_loss, 0.0);
  // 4 N m > 3.5 N m from t = 0.1 s: accelerates at 0.5 / 0.05 = 10 rad/s^2. The release step is BDF1 (angle
  // error a dt^2 / 2 = 5e-6 rad), then BDF2 is exact for a constant acceleration but carries that offset
  // (measured 7.5e-6 rad = 1.5 a dt^2); tolerance 2 a dt^2 = 2e-5 rad. The rate is linear: exact to round-off.
  for (int n = 0; n < 100; ++n) coupled_step(roll, 1e-3, [](double) { return 4.0; });
  EXPECT_NEAR(roll.committed().theta, 0.2 + 0.5 * 10.0 * 0.1 * 0.1, 2e-5);
  EXPECT_NEAR(roll.committed().rate, 1.0, 1e-12);
  EXPECT_NEAR(roll.committed().accel, 10.0, 1e-12);
}

// Energy account per damped period of the spring-damper of (a), spring supplied as the aero moment.
TEST(FreeRoll, EnergyBalancePerCycleClosesToTheDiscretizationError) {
  const Oscillator o;
  const double period = 2 * kPi / o.wd();
  std::vector<double> balances;
  for (int steps_per_period : {200, 400, 800}) {
    FreeRollOptions options;
    options.inertia = o.inertia;
    options.viscous_friction = o.damping();
    options.subiteration_tolerance = 1e-13;
    const auto spring = [&](double theta) { return -o.stiffness * theta; };
    FreeRoll roll(options, {0.0, o.theta0, 0.0, spring(o.theta0)});
    const double dt = period / steps_per_period;
    std::vector<EnergyAccount> marks{roll.energy()};
    for (int cycle = 0; cycle < 3; ++cycle) {
      for (int n = 0; n < steps_per_period; ++n) coupled_step(roll, dt, spring);
      marks.push_back(roll.energy());
    }
    double worst_balance = 0.0;
    const auto mech = [&](double t) {
      return 0.5 * o.inertia * o.rate(t) * o.rate(t) + 0.5 * o.stiffness * o.theta(t) * o.theta(t);
    };
    // The integrator's own cycle account (maximum to maximum of theta): the period to within a step, the
    // friction loss of that interval against the exact one (3 %, as below), the balance as small.
    ASSERT_GE(roll.completed_cycles(), 1);
    {
      const EnergyAccount c = roll.last_cycle();
      const double t0 = roll.last_cycle_start_time(), t1 = t0 + c.time;
      EXPECT_NEAR(c.time, period, 1.01 * dt);
      EXPECT_NEAR(c.friction_loss, mech(t0) - mech(t1), 0.03 * (mech(t0) - mech(t1)));
      EXPECT_LT(std::abs(roll.last_cycle_balance()), 0.02 * (mech(t0) - mech(t1)));
      std::printf("%d steps/period, integrator's last cycle: period %.6f s (exact %.6f), friction %.6e (exact %.6e), "
                  "balance %.3e J\n", steps_per_period, c.time, period, c.friction_loss, mech(t0) - mech(t1),
                  roll.last_cycle_balance());
    }
    for (int cycle = 0; cycle < 3; ++cycle) {
      const double t0 = cycle * period, t1 = t0 + period;
      const EnergyAccount d = marks[cycle + 1].minus(marks[cycle]);
      // Exact: aero work = -(spring energy change); friction loss = drop of kinetic + spring energy.
      const double exact_work = -0.5 * o.stiffness * (o.theta(t1) * o.theta(t1) - o.theta(t0) * o.theta(t0));
      const double exact_loss = mech(t0) - mech(t1);
      const double balance = marks[cycle + 1].balance_since(marks[cycle]);
      std::printf("%d steps/period, cycle %d: aero work %.6e (exact %.6e), friction %.6e (exact %.6e), balance %.3e J\n",
                  steps_per_period, cycle, d.aero_work, exact_work, d.friction_loss, exact_loss, balance);
      // 200 steps per period: the BDF2 damping and phase errors are ~1 % of the per-cycle loss; 3 % tolerance.
      EXPECT_NEAR(d.friction_loss, exact_loss, 0.03 * exact_loss);
      EXPECT_NEAR(d.aero_work, exact_work, 0.03 * exact_loss);
      worst_balance = std::max(worst_balance, std::abs(balance));
      EXPECT_LT(std::abs(balance), 0.02 * exact_loss);
    }
    balances.push_back(worst_balance);
  }
  for (std::size_t i = 1; i < balances.size(); ++i) {
    const double order = std::log2(balances[i - 1] / balances[i]);
    std::printf("balance order %.3f\n", order);
    EXPECT_GT(order, 1.8);  // the balance residual is a discretization error of second order
  }
}

// Strong coupling with the moment M = -k theta - c_a theta' of the guess (a spring and an aerodynamic
// damping, as the flow returns them) must reproduce the monolithic implicit BDF2 solution (the same k, c_a
// as options) for any step: with Aitken relaxation the sub-iteration converges where the plain fixed point
// (contraction k dt^2 / (a0^2 I) + c_a dt / (a0 I) > 1) diverges. Reference: the monolithic run; tolerance
// 1e-9 rad over 20 s (sub-iteration tolerance 1e-12 rad per step). Loose coupling is printed for the record
// (it is explicit in the moment: stable only for small w dt and c_a dt / I; docs/verification/motion.md).
TEST(FreeRoll, StrongCouplingMatchesTheMonolithicSolutionAtAnyStep) {
  const double k = 4 * kPi * kPi, inertia = 1.0, theta0 = 0.1;
  for (double ca : {0.0, 0.6, 6.0, 60.0}) {
    for (double wdt : {0.05, 0.5, 2.0}) {
      const double dt = wdt / std::sqrt(k / inertia);
      const int steps = static_cast<int>(20.0 / dt);
      FreeRollOptions monolithic_options;
      monolithic_options.inertia = inertia;
      monolithic_options.spring_stiffness = k;
      monolithic_options.viscous_friction = ca;
      FreeRoll monolithic(monolithic_options, {0.0, theta0, 0.0, 0.0});
      double worst = 0.0;
      int corrections[2] = {0, 0};
      bool finite[3] = {true, true, true};
      for (int variant = 0; variant < 3; ++variant) {  // strong aitken, strong constant, loose
        FreeRollOptions options;
        options.inertia = inertia;
        options.coupling = variant == 2 ? "loose" : "strong";
        options.relaxation = variant == 1 ? "constant" : "aitken";
        options.subiteration_tolerance = 1e-12;
        options.max_subiterations = 100;
        FreeRoll roll(options, {0.0, theta0, 0.0, -k * theta0});
        for (int n = 0; n < steps; ++n) {
          roll.predict(dt);
          for (int c = 1;; ++c) {
            const AngleState g = roll.guess();
            const double change = roll.correct(-k * g.theta - ca * g.rate);
            if (variant < 2) ++corrections[variant];
            if (roll.subiteration_done(change, c)) break;
          }
          roll.commit();
          if (variant == 0) {
            monolithic.predict(dt);
            monolithic.correct(0.0);
            monolithic.commit();
            worst = std::max(worst, std::abs(roll.committed().theta - monolithic.committed().theta));
          }
          if (!(std::abs(roll.committed().theta) < 10 * theta0)) {  // diverged (or NaN)
            finite[variant] = false;
            break;
          }
        }
      }
      const auto per_step = [&](int v) {
        return finite[v] ? std::to_string(double(corrections[v]) / steps).substr(0, 4) : std::string("diverged");
      };
      std::printf("c_a %5.1f w dt %4.2f: strong-aitken vs monolithic %.2e rad, corrections/step aitken %s, "
                  "constant w = 1 %s; loose %s\n",
                  ca, wdt, worst, per_step(0).c_str(), per_step(1).c_str(), finite[2] ? "stable" : "diverged");
      EXPECT_TRUE(finite[0]);
      EXPECT_LT(worst, 1e-9) << "c_a " << ca << " w dt " << wdt;
    }
  }
}

// Loose coupling is explicit in the moment: its stability limit, for M = -k theta - c_a theta' supplied
// through the coupling, measured by long runs (bisection on growth over 4000 steps) against the spectral
// radius of the step map derived by hand: BDF2 on (theta, omega) with the moment 2 M^n - M^{n-1} in the
// prediction and M(predicted state) in the one correction, state (theta, omega, M) at n and n-1.
// Tolerance 2 % on the limit (growth near the limit is slow, so the run-based bisection is approximate).
double loose_spectral_radius(double k, double ca, double dt) {
  const double a0 = 1.5, a1 = -2.0, a2 = 0.5, inertia = 1.0;
  // z = (theta^n, theta^{n-1}, omega^n, omega^{n-1}, M^n, M^{n-1}); one BDF2 solve for input moment m:
  // omega = (m dt / I - a1 omega^n - a2 omega^{n-1}) / a0, theta = (dt omega - a1 theta^n - a2 theta^{n-1}) / a0.
  Eigen::Matrix<double, 6, 6> map;
  for (int j = 0; j < 6; ++j) {
    Eigen::Matrix<double, 6, 1> z = Eigen::Matrix<double, 6, 1>::Zero();
    z[j] = 1.0;
    const auto solve = [&](double m, double& theta, double& omega) {
      omega = (m * dt / inertia - a1 * z[2] - a2 * z[3]) / a0;
      theta = (dt * omega - a1 * z[0] - a2 * z[1]) / a0;
    };
    double tp, wp, tc, wc;
    solve(2 * z[4] - z[5], tp, wp);
    const double m = -k * tp - ca * wp;
    solve(m, tc, wc);
    map.col(j) << tc, z[0], wc, z[2], m, z[4];
  }
  return map.eigenvalues().cwiseAbs().maxCoeff();
}

bool loose_run_stays_bounded(double k, double ca, double dt) {
  FreeRollOptions options;
  options.inertia = 1.0;
  options.coupling = "loose";
  FreeRoll roll(options, {0.0, 0.1, 0.1, -k * 0.1 - ca * 0.1});
  for (int n = 0; n < 4000; ++n) {
    roll.predict(dt);
    const AngleState g = roll.guess();
    roll.correct(-k * g.theta - ca * g.rate);
    roll.commit();
  }
  return std::abs(roll.committed().theta) < 1.0;
}

TEST(FreeRoll, LooseCouplingStabilityLimitMatchesTheStepMap) {
  const auto bisect = [](const std::function<bool(double)>& stable) {
    double lo = 0.01, hi = 4.0;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      (stable(mid) ? lo : hi) = mid;
    }
    return lo;
  };
  // Spring only (k = 1, so w dt = dt), damping only (c_a = 1, I = 1, so c_a dt / I = dt).
  for (int variant = 0; variant < 2; ++variant) {
    const double k = variant == 0 ? 1.0 : 0.0, ca = variant == 0 ? 0.0 : 1.0;
    const double by_map = bisect([&](double dt) { return loose_spectral_radius(k, ca, dt) <= 1.0 + 1e-12; });
    const double by_runs = bisect([&](double dt) { return loose_run_stays_bounded(k, ca, dt); });
    std::printf("loose coupling stability limit, %s: %.4f (step map), %.4f (runs)\n",
                variant == 0 ? "spring only, w dt" : "damping only, c_a dt / I", by_map, by_runs);
    EXPECT_NEAR(by_runs, by_map, 0.02 * by_map);
  }
}

TEST(FreeRoll, ExternalMomentIsImplicitAndBookedAsExternalWork) {
  // The spring as option, as implicit callback, as coupled aero moment (strong): the same BDF2 solution.
  const Oscillator o;
  FreeRollOptions with_spring;
  with_spring.inertia = o.inertia;
  with_spring.viscous_friction = o.damping();
  with_spring.spring_stiffness = o.stiffness;
  FreeRollOptions plain = with_spring;
  plain.spring_stiffness = 0.0;
  FreeRoll a(with_spring, {0.0, o.theta0, 0.0, 0.0});
  FreeRoll b(plain, {0.0, o.theta0, 0.0, 0.0});
  b.set_external_moment([&](double, double theta, double) { return -o.stiffness * theta; });
  for (int n = 0; n < 500; ++n) {
    coupled_step(a, 2e-3, [](double) { return 0.0; });
    coupled_step(b, 2e-3, [](double) { return 0.0; });
  }
  EXPECT_NEAR(a.committed().theta, b.committed().theta, 1e-12);  // Newton with a finite-difference slope
  EXPECT_NEAR(a.committed().theta, o.theta(1.0), 1e-4);
  // Option spring: stored energy; callback spring: its work.
  EXPECT_NEAR(b.energy().external_work, -(a.energy().spring - a.initial_energy().spring), 1e-9);
}

TEST(FreeRoll, StopsAreInelasticOrRestitutive) {
  FreeRollOptions options;
  options.inertia = 2.0;
  options.angle_max = 0.1;
  FreeRoll inelastic(options, {0.0, 0.0, 0.0, 4.0});
  for (int n = 0; n < 1000; ++n) coupled_step(inelastic, 1e-3, [](double) { return 4.0; });
  EXPECT_EQ(inelastic.committed().theta, 0.1);
  EXPECT_EQ(inelastic.committed().rate, 0.0);
  // All the work M * 0.1 went into the impact (the kinetic energy at the stop).
  EXPECT_NEAR(inelastic.energy().impact_loss, 0.4, 0.4 * 0.02);
  EXPECT_NEAR(inelastic.energy().balance_since(inelastic.initial_energy()), 0.0, 0.4 * 0.02);

  options.restitution = 1.0;  // elastic: bounces back to where it started (theta = 0), first order in dt
  FreeRoll elastic(options, {0.0, 0.0, 0.0, 4.0});
  double lowest_after_impact = 1.0;
  bool hit = false;
  for (int n = 0; n < 7000; ++n) {  // impact at sqrt(2 * 0.1 / 2) = 0.316 s, back at 0 at 0.632 s
    coupled_step(elastic, 1e-4, [](double) { return 4.0; });
    hit = hit || elastic.committed().theta == 0.1;
    if (hit) lowest_after_impact = std::min(lowest_after_impact, elastic.committed().theta);
  }
  EXPECT_TRUE(hit);
  EXPECT_NEAR(lowest_after_impact, 0.0, 2e-3);  // the impact is located to within a step: O(dt) in the rebound
}

TEST(FreeRoll, VariableStepsKeepSecondOrder) {
  const Oscillator o;
  std::vector<double> errors;
  for (int base : {200, 400, 800}) {
    FreeRollOptions options;
    options.inertia = o.inertia;
    options.viscous_friction = o.damping();
    options.spring_stiffness = o.stiffness;
    FreeRoll roll(options, {0.0, o.theta0, 0.0, 0.0});
    const double dt = 1.0 / base;
    double t = 0.0, error = 0.0;
    for (int n = 0; t < 1.0 - 1e-12; ++n) {
      const double h = (n % 2 == 0) ? 0.8 * dt : 1.2 * dt;  // alternating step ratio 1.5 and 0.67
      coupled_step(roll, h, [](double) { return 0.0; });
      t += h;
      error = std::max(error, std::abs(roll.committed().theta - o.theta(t)));
    }
    errors.push_back(error);
  }
  for (std::size_t i = 1; i < errors.size(); ++i) EXPECT_NEAR(std::log2(errors[i - 1] / errors[i]), 2.0, 0.15);
}

TEST(FreeRoll, ResumeFromStateIsBitIdentical) {
  FreeRollOptions options;
  options.inertia = 0.05;
  options.viscous_friction = 0.01;
  options.coulomb_friction = 0.2;
  options.spring_stiffness = 3.0;
  options.angle_max = 0.35;
  options.restitution = 0.3;
  const auto moment = [](double theta) { return 1.5 - 2.0 * theta * theta; };
  FreeRoll reference(options, {0.0, 0.3, -1.0, moment(0.3)});
  for (int n = 0; n < 2000; ++n) coupled_step(reference, 1e-3, moment);

  FreeRoll first(options, {0.0, 0.3, -1.0, moment(0.3)});
  for (int n = 0; n < 700; ++n) coupled_step(first, 1e-3, moment);
  first.predict(1e-3);  // interrupted mid-step
  const std::vector<double> saved = first.state();
  FreeRoll resumed(options, {0.0, 0.0, 0.0, 0.0});
  resumed.restore(saved);
  EXPECT_EQ(resumed.state(), saved);
  ASSERT_TRUE(resumed.pending());
  for (int corrections = 1;; ++corrections)
    if (resumed.subiteration_done(resumed.correct(moment(resumed.guess().theta)), corrections)) break;
  resumed.commit();
  for (int n = 701; n < 2000; ++n) coupled_step(resumed, 1e-3, moment);
  EXPECT_EQ(resumed.state(), reference.state());  // every double, bit for bit
  EXPECT_THROW(resumed.restore(std::vector<double>(3, 0.0)), std::invalid_argument);
}

TEST(FreeRoll, OptionsAndCallOrderAreChecked) {
  FreeRollOptions options;
  EXPECT_EQ(options.validate("motion.wing"), "motion.wing.inertia: free_roll needs inertia > 0 kg m^2 (got 0)");
  options.inertia = 1.0;
  EXPECT_EQ(options.validate(), "");
  options.coupling = "tight";
  EXPECT_EQ(options.validate("motion.wing"), "motion.wing.coupling: must be \"loose\" or \"strong\" (got \"tight\")");
  options.coupling = "loose";
  options.max_subiterations = 0;
  EXPECT_NE(options.validate("m").find("m.max_subiterations"), std::string::npos);
  options.max_subiterations = 3;
  options.restitution = 1.5;
  EXPECT_NE(options.validate("m").find("m.restitution"), std::string::npos);
  options.restitution = 0.0;
  options.angle_max = 0.2;
  EXPECT_THROW(FreeRoll(options, {0.0, 0.3, 0.0, 0.0}, "motion.wing"), std::invalid_argument);

  FreeRoll roll(options, {0.0, 0.0, 0.0, 0.0});
  EXPECT_THROW(roll.correct(0.0), std::logic_error);
  EXPECT_THROW(roll.commit(), std::logic_error);
  roll.predict(0.01);
  EXPECT_THROW(roll.predict(0.01), std::logic_error);
  EXPECT_THROW(roll.set_initial_aero_moment(1.0), std::logic_error);
  EXPECT_TRUE(roll.subiteration_done(1.0, 1));  // loose: one correction
  EXPECT_FALSE(roll.subiteration_done(1.0, 0));
}

}  // namespace
}  // namespace wingrock::fullorder
