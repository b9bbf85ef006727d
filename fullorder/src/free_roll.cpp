#include "wingrock/fullorder/free_roll.hpp"

#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wingrock::fullorder {
namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// BDF coefficients a0 y^{n+1} + a1 y^n + a2 y^{n-1} = dt f^{n+1}; variable-step BDF2 with r = dt / dt_prev.
struct Bdf {
  double a0, a1, a2;
};
Bdf bdf_coefficients(bool second_order, double dt, double dt_prev) {
  if (!second_order) return {1.0, -1.0, 0.0};
  const double r = dt / dt_prev;
  return {(1.0 + 2.0 * r) / (1.0 + r), -(1.0 + r), r * r / (1.0 + r)};
}

constexpr int kStateVersion = 3;
constexpr std::size_t kStateSize = 65;

}  // namespace

std::string FreeRollOptions::validate(const std::string& key) const {
  const auto name = [&](const char* option) { return key + "." + option; };
  if (!(inertia > 0.0) || !std::isfinite(inertia))
    return name("inertia") + ": free_roll needs inertia > 0 kg m^2 (got " + number(inertia) + ")";
  if (!(viscous_friction >= 0.0) || !std::isfinite(viscous_friction))
    return name("viscous_friction") + ": must be >= 0 N m s/rad (got " + number(viscous_friction) + ")";
  if (!(coulomb_friction >= 0.0) || !std::isfinite(coulomb_friction))
    return name("coulomb_friction") + ": must be >= 0 N m (got " + number(coulomb_friction) + ")";
  if (!(spring_stiffness >= 0.0) || !std::isfinite(spring_stiffness))
    return name("spring_stiffness") + ": must be >= 0 N m/rad (got " + number(spring_stiffness) + ")";
  if (!std::isfinite(spring_neutral))
    return name("spring_neutral") + ": must be finite (got " + number(spring_neutral) + ")";
  if (std::isnan(angle_min) || std::isnan(angle_max) || !(angle_min < angle_max))
    return name("angle_min") + " / " + name("angle_max") + ": limits need min < max (got " + number(angle_min) +
           " >= " + number(angle_max) + " rad)";
  if (!(restitution >= 0.0 && restitution <= 1.0))
    return name("restitution") + ": must be in [0, 1] (got " + number(restitution) + ")";
  if (coupling != "loose" && coupling != "strong")
    return name("coupling") + ": must be \"loose\" or \"strong\" (got \"" + coupling + "\")";
  if (!(subiteration_tolerance > 0.0))
    return name("subiteration_tolerance") + ": must be > 0 rad (got " + number(subiteration_tolerance) + ")";
  if (max_subiterations < 1)
    return name("max_subiterations") + ": must be >= 1 (got " + std::to_string(max_subiterations) + ")";
  if (relaxation != "aitken" && relaxation != "constant")
    return name("relaxation") + ": must be \"aitken\" or \"constant\" (got \"" + relaxation + "\")";
  if (!(initial_relaxation > 0.0 && initial_relaxation <= 1.0))
    return name("initial_relaxation") + ": must be in (0, 1] (got " + number(initial_relaxation) + ")";
  return {};
}

double EnergyAccount::balance_since(const EnergyAccount& earlier) const {
  const EnergyAccount d = minus(earlier);
  return (d.kinetic + d.spring) - (d.aero_work + d.external_work - d.friction_loss - d.impact_loss);
}

EnergyAccount EnergyAccount::minus(const EnergyAccount& earlier) const {
  return {aero_work - earlier.aero_work,         external_work - earlier.external_work,
          friction_loss - earlier.friction_loss, impact_loss - earlier.impact_loss,
          kinetic - earlier.kinetic,             spring - earlier.spring,
          time - earlier.time};
}

FreeRoll::FreeRoll(const FreeRollOptions& options, const FreeRollInitial& initial, const std::string& key)
    : options_(options) {
  if (const std::string error = options.validate(key); !error.empty()) throw std::invalid_argument(error);
  if (!(initial.theta >= options.angle_min && initial.theta <= options.angle_max))
    throw std::invalid_argument(key + ": initial angle " + number(initial.theta) + " rad lies outside the limits [" +
                                number(options.angle_min) + ", " + number(options.angle_max) + "] rad");
  t_ = initial.time;
  theta_ = initial.theta;
  rate_ = initial.rate;
  set_initial_aero_moment(initial.aero_moment);
  energy_.kinetic = kinetic(rate_);
  energy_.spring = spring(theta_);
  energy_.time = t_;
  energy0_ = energy_;
}

void FreeRoll::set_initial_aero_moment(double aero_moment) {
  if (step_ > 0 || pending_)
    throw std::logic_error("FreeRoll::set_initial_aero_moment: only before the first step");
  moment_ = aero_moment;
  const double net = moment_ + external_moment_ - options_.spring_stiffness * (theta_ - options_.spring_neutral) -
                     options_.viscous_friction * rate_;
  if (rate_ == 0.0 && std::abs(net) <= options_.coulomb_friction) {
    stuck_ = true;
    accel_ = 0.0;
  } else {
    const double s = rate_ != 0.0 ? (rate_ > 0.0 ? 1.0 : -1.0) : (net > 0.0 ? 1.0 : -1.0);
    stuck_ = false;
    accel_ = (net - options_.coulomb_friction * s) / options_.inertia;
  }
}

double FreeRoll::kinetic(double rate) const { return 0.5 * options_.inertia * rate * rate; }
double FreeRoll::spring(double theta) const {
  const double d = theta - options_.spring_neutral;
  return 0.5 * options_.spring_stiffness * d * d;
}

void FreeRoll::set_external_moment(std::function<double(double, double, double)> moment) {
  external_ = std::move(moment);
  if (step_ == 0 && !pending_) {
    external_moment_ = external_ ? external_(t_, theta_, rate_) : 0.0;
    set_initial_aero_moment(moment_);  // the initial acceleration includes M_ext
  }
}

FreeRoll::Solution FreeRoll::solve_step(double aero_moment) const {
  const FreeRollOptions& o = options_;
  const Bdf b = bdf_coefficients(have_prev_, dt_, dt_prev_);
  const double h_theta = b.a1 * theta_ + b.a2 * theta_prev_;
  const double h_rate = b.a1 * rate_ + b.a2 * rate_prev_;
  const double t1 = t_ + dt_;
  const auto theta_of = [&](double rate) { return (dt_ * rate - h_theta) / b.a0; };
  const auto external = [&](double rate) { return external_ ? external_(t1, theta_of(rate), rate) : 0.0; };
  // F(omega): the step residual without Coulomb friction; its linear part is A omega + B.
  const double a = o.inertia * b.a0 / dt_ + o.viscous_friction + o.spring_stiffness * dt_ / b.a0;
  const double bconst = o.inertia * h_rate / dt_ + o.spring_stiffness * (-h_theta / b.a0 - o.spring_neutral) - aero_moment;
  const auto residual = [&](double rate) { return a * rate + bconst - external(rate); };

  Solution s{};
  const double f0 = residual(0.0);
  if (std::abs(f0) <= o.coulomb_friction) {
    s.theta = theta_;
    s.rate = 0.0;
    s.accel = 0.0;
    s.friction_sign = 0.0;
    s.stuck = true;
  } else {
    const double sign = f0 < 0.0 ? 1.0 : -1.0;  // the direction of motion; friction opposes it
    const double coulomb = o.coulomb_friction * sign;
    double rate = -(bconst + coulomb) / a;
    if (external_) {  // Newton with a finite-difference slope of M_ext
      for (int iteration = 0; iteration < 50; ++iteration) {
        const double g = residual(rate) + coulomb;
        const double h = 1e-7 * (1.0 + std::abs(rate));
        const double slope = a - (external(rate + h) - external(rate - h)) / (2.0 * h);
        const double step = g / slope;
        rate -= step;
        if (std::abs(step) <= 1e-15 * (1.0 + std::abs(rate))) break;
      }
    }
    s.rate = rate;
    s.theta = theta_of(rate);
    s.friction_sign = sign;
    s.stuck = false;
  }
  // Stops.
  const double limit = s.theta > o.angle_max ? o.angle_max : (s.theta < o.angle_min ? o.angle_min : s.theta);
  if (limit != s.theta) {
    s.theta = limit;
    s.impact = true;
    s.impact_loss = 0.5 * o.inertia * s.rate * s.rate * (1.0 - o.restitution * o.restitution);
    s.rate = -o.restitution * s.rate;
    s.friction_sign = s.rate > 0.0 ? 1.0 : (s.rate < 0.0 ? -1.0 : 0.0);
  }
  if (!s.stuck) {
    const double ext = external_ ? external_(t1, s.theta, s.rate) : 0.0;
    s.accel = (aero_moment + ext - o.spring_stiffness * (s.theta - o.spring_neutral) - o.viscous_friction * s.rate -
               o.coulomb_friction * s.friction_sign) / o.inertia;
  }
  return s;
}

double FreeRoll::predict(double dt) {
  if (pending_) throw std::logic_error("FreeRoll::predict: the previous step was not committed");
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("FreeRoll::predict: time step must be > 0 s (got " + number(dt) + ")");
  dt_ = dt;
  double extrapolated = moment_;
  if (have_moment_prev_) extrapolated = moment_ + (moment_ - moment_prev_) * dt / dt_prev_;
  pending_moment_ = extrapolated;
  corrections_ = 0;
  residual_prev_ = 0.0;
  relaxation_prev_ = options_.initial_relaxation;
  pending_solution_ = solve_step(extrapolated);
  pending_ = true;
  return pending_solution_.theta;
}

double FreeRoll::correct(double aero_moment) {
  if (!pending_) throw std::logic_error("FreeRoll::correct: no step pending (call predict first)");
  double input = aero_moment;
  if (options_.coupling == "strong") {
    const double residual = aero_moment - pending_moment_;
    double w = options_.initial_relaxation;
    if (corrections_ > 0 && options_.relaxation == "aitken") {
      const double dr = residual - residual_prev_;
      w = dr != 0.0 ? -relaxation_prev_ * residual_prev_ / dr : relaxation_prev_;
      if (!std::isfinite(w) || w == 0.0) w = relaxation_prev_;
    }
    input = pending_moment_ + w * residual;
    residual_prev_ = residual;
    relaxation_prev_ = w;
  }
  ++corrections_;
  const Solution s = solve_step(input);
  const double change = std::abs(s.theta - pending_solution_.theta);
  pending_solution_ = s;
  pending_moment_ = input;
  return change;
}

bool FreeRoll::subiteration_done(double change, int corrections) const {
  if (corrections < 1) return false;
  if (options_.coupling == "loose") return true;
  return change < options_.subiteration_tolerance || corrections >= options_.max_subiterations;
}

void FreeRoll::commit() {
  if (!pending_) throw std::logic_error("FreeRoll::commit: no step pending (call predict first)");
  const Solution& s = pending_solution_;
  const double dtheta = s.theta - theta_;
  const double ext1 = external_ ? external_(t_ + dt_, s.theta, s.rate) : 0.0;
  energy_.aero_work += 0.5 * (pending_moment_ + moment_) * dtheta;
  energy_.external_work += 0.5 * (ext1 + external_moment_) * dtheta;
  energy_.friction_loss +=
      options_.viscous_friction * 0.5 * (s.rate + rate_) * dtheta + options_.coulomb_friction * std::abs(dtheta);
  energy_.impact_loss += s.impact ? s.impact_loss : 0.0;
  energy_.kinetic = kinetic(s.rate);
  energy_.spring = spring(s.theta);
  energy_.time = t_ + dt_;

  if (rate_ > 0.0 && s.rate <= 0.0) {  // a maximum of theta: one cycle since the previous maximum
    if (have_cycle_mark_) {
      cycle_start_ = cycle_mark_;
      cycle_end_ = energy_;
      ++cycles_;
    }
    cycle_mark_ = energy_;
    have_cycle_mark_ = true;
  }
  theta_prev_ = theta_;
  rate_prev_ = rate_;
  theta_ = s.theta;
  rate_ = s.rate;
  accel_ = s.accel;
  moment_prev_ = moment_;
  moment_ = pending_moment_;
  external_moment_ = ext1;
  have_moment_prev_ = true;
  dt_prev_ = dt_;
  t_ += dt_;
  have_prev_ = !(s.stuck || s.impact);  // BDF1 after a discontinuity
  stuck_ = s.stuck;
  ++step_;
  pending_ = false;
}

AngleState FreeRoll::guess() const {
  if (pending_) return {pending_solution_.theta, pending_solution_.rate, pending_solution_.accel};
  return committed();
}

double FreeRoll::time() const { return pending_ ? t_ + dt_ : t_; }

AngleState FreeRoll::committed() const { return {theta_, rate_, accel_}; }

std::vector<double> FreeRoll::state() const {
  const Solution& s = pending_solution_;
  std::vector<double> out{double(kStateVersion),
                          t_, theta_, rate_, accel_, theta_prev_, rate_prev_, moment_, moment_prev_, external_moment_,
                          dt_prev_, double(have_prev_), double(have_moment_prev_), double(stuck_), double(step_),
                          double(pending_), dt_, pending_moment_, double(corrections_), residual_prev_,
                          relaxation_prev_,
                          s.theta, s.rate, s.accel, s.friction_sign, double(s.stuck), double(s.impact), s.impact_loss};
  out.push_back(double(cycles_));
  out.push_back(double(have_cycle_mark_));
  for (const EnergyAccount* e : {&energy_, &energy0_, &cycle_mark_, &cycle_start_, &cycle_end_})
    for (double v : {e->aero_work, e->external_work, e->friction_loss, e->impact_loss, e->kinetic, e->spring, e->time})
      out.push_back(v);
  assert(out.size() == kStateSize);
  return out;
}

void FreeRoll::restore(const std::vector<double>& state) {
  if (state.size() != kStateSize || state[0] != double(kStateVersion))
    throw std::invalid_argument("FreeRoll::restore: expected a state of " + std::to_string(kStateSize) +
                                " values (version " + std::to_string(kStateVersion) + "), got " +
                                std::to_string(state.size()));
  std::size_t i = 1;
  const auto next = [&] { return state[i++]; };
  t_ = next(); theta_ = next(); rate_ = next(); accel_ = next(); theta_prev_ = next(); rate_prev_ = next();
  moment_ = next(); moment_prev_ = next(); external_moment_ = next(); dt_prev_ = next();
  have_prev_ = next() != 0.0; have_moment_prev_ = next() != 0.0; stuck_ = next() != 0.0;
  step_ = static_cast<long>(next());
  pending_ = next() != 0.0; dt_ = next(); pending_moment_ = next();
  corrections_ = static_cast<int>(next()); residual_prev_ = next(); relaxation_prev_ = next();
  Solution& s = pending_solution_;
  s.theta = next(); s.rate = next(); s.accel = next(); s.friction_sign = next();
  s.stuck = next() != 0.0; s.impact = next() != 0.0; s.impact_loss = next();
  cycles_ = static_cast<int>(next());
  have_cycle_mark_ = next() != 0.0;
  for (EnergyAccount* e : {&energy_, &energy0_, &cycle_mark_, &cycle_start_, &cycle_end_}) {
    e->aero_work = next(); e->external_work = next(); e->friction_loss = next(); e->impact_loss = next();
    e->kinetic = next(); e->spring = next(); e->time = next();
  }
}

}  // namespace wingrock::fullorder
