#pragma once
// Synthetic campaign records generated from any rom::RollModel — the truth of identification tests.
//
// Independence from the fits: forced records integrate the model's internal states with classical RK4
// on a fine substep (<= max_substep, and at least `substeps_per_sample` per sample) with phi(t) and p(t)
// evaluated analytically at every stage, and free records integrate the rig (dynamics::RigSystem) with
// CVODE; neither uses the exponential update of lag_fit.hpp. Static points are Cl at p = 0 with the
// model's steady internal state (RollModel::steady_internal_state).
//
// Noise: Gaussian, added to Cl only, with standard deviation noise_std + noise_fraction * (range of the
// record's clean Cl); deterministic for a given seed and record name (the generator is seeded with
// both). Records carry the rig's conditions (alpha, speed, density, span, area, inertia), provenance
// source "synthetic", and columns t, phi, p (optional), Cl (SI, radians).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "wingrock/datasets/campaign.hpp"
#include "wingrock/rom/rig_parameters.hpp"
#include "wingrock/rom/roll_model.hpp"

namespace wingrock::identification {

struct SyntheticNoise {
  double noise_std = 0.0;       // Cl units, >= 0
  double noise_fraction = 0.0;  // of the record's clean Cl range (max - min), >= 0
  unsigned seed = 1;
  std::string validate() const;
};

// phi(t) = phi0 + amplitude sin(2 pi f t), t = 0 .. duration sampled every sample_interval (the last
// sample at or before duration). The internal states start from the steady state at the phi and p of
// t = -settle_periods / f (motion running since then), so that settle_periods > a few tau1 f gives a
// record cut out of a periodic run and settle_periods = 0 one started from steady flow at t = 0.
struct ForcedRecordSpec {
  std::string name;            // empty: "forced_a<alpha_deg>_f<f>_A<amplitude_deg>"
  double alpha = 0.0;          // rad
  double phi0 = 0.0;           // rad
  double amplitude = 0.0;      // rad, > 0
  double frequency = 0.0;      // Hz, > 0
  double duration = 0.0;       // s, > 0
  double sample_interval = 0.0;  // s, > 0 and <= duration
  double settle_periods = 3.0;   // >= 0
  bool include_p = true;       // write the exact p column (else the fit differentiates phi)
  int substeps_per_sample = 8;   // >= 1, RK4 substeps per sample interval (at least)
  double max_substep = 2e-4;     // s, > 0, RK4 substep bound
  std::string validate() const;
};

// A release of the rig from rest (or any state) at (phi0, p0) with the model's steady internal state.
struct FreeRecordSpec {
  std::string name;  // empty: "free_a<alpha_deg>_phi<phi0_deg>"
  double alpha = 0.0;            // rad
  double phi0 = 0.0;             // rad
  double p0 = 0.0;               // rad/s
  double duration = 0.0;         // s, > 0
  double sample_interval = 0.0;  // s, > 0 and <= duration
  bool include_p = true;
  double relative_tolerance = 1e-10;  // CVODE
  double absolute_tolerance = 1e-12;
  std::string validate() const;
};

// `parameters`: the model's parameter vector; empty = model.default_parameters().
// All throw std::invalid_argument naming the broken constraint (invalid spec, rig or noise, wrong
// parameter count); synthesize_free_record throws std::runtime_error when CVODE fails.
datasets::Record synthesize_forced_record(const rom::RollModel& model, const rom::RigParameters& rig,
                                          const ForcedRecordSpec& spec, const SyntheticNoise& noise = {},
                                          const Eigen::VectorXd& parameters = {});

datasets::Record synthesize_free_record(const rom::RollModel& model, const rom::RigParameters& rig,
                                        const FreeRecordSpec& spec, const SyntheticNoise& noise = {},
                                        const Eigen::VectorXd& parameters = {});

// Static points at the roll angles `phi` (rad) and sting angle alpha (rad). `name` empty:
// "static_a<alpha_deg>".
datasets::Record synthesize_static_record(const rom::RollModel& model, const rom::RigParameters& rig, double alpha,
                                          const std::vector<double>& phi, const SyntheticNoise& noise = {},
                                          const std::string& name = {}, const Eigen::VectorXd& parameters = {});

}  // namespace wingrock::identification
