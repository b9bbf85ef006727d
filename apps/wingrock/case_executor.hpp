#pragma once
// Case executors: what turns one planned campaign case into its records. The interface is CaseRunner
// (campaign_runner.hpp: run(case, case folder, resume) -> records); executors are chosen by name:
//   "cfd"    the full-order solver, `wingrock solve` on the case file (solve_case_runner);
//   "model"  a reduced-order model file evaluated along the case's prescribed motion (planning studies
//            of the adaptive campaign, and its tests). Its records carry provenance source "model" and
//            the model file; they are never CFD results and are never labelled so.
//
// The model executor reads the same case file the CFD would run: a static case is the wing at sting
// pitch theta rolled by phi (CampaignCase::theta, ::phi); a forced case is the motion node with law
// "fourier" (mean_deg, amplitude_deg, frequency_Hz) sampled at t_k = k / (f steps_per_period),
// k = 0 .. time.steps - 1. Static: Cl = the model's Cl at (theta, phi, p = 0) with its steady internal
// state. Forced: the internal states start steady at phi(0) (as rom's steady_internal_state) and are
// integrated by classical RK4 with the motion known in closed form, `substeps` steps per sample — the
// method of scripts/synthetic_campaign.py. Conditions (V, rho, S, b, inertia) are the model's rig.
// Gaussian noise of standard deviation noise_cl (Cl units) is added to Cl, drawn from a generator
// seeded by (seed, FNV-1a of the case name): a case gives the same record whenever and wherever it runs.
// Free and rotary cases are refused (an error naming the case).

#include <cstdint>
#include <filesystem>
#include <string>

#include "wingrock/campaign_runner.hpp"

namespace wingrock::cli {

struct ModelExecutorOptions {
  std::filesystem::path model_file;  // a lag / derivative / polynomial model file (docs/model-files.md)
  double noise_cl = 0.0;             // standard deviation of the noise added to Cl, >= 0 (Cl units)
  std::uint64_t seed = 1;            // noise seed (combined with the case name)
  int substeps = 8;                  // RK4 steps per stored sample of a forced case, >= 1

  // Empty when valid; else "key: constraint" naming the option.
  std::string validate() const;
};

// The "model" executor. Throws UsageError when the model file does not load.
CaseRunner model_case_runner(const ModelExecutorOptions& options);

}  // namespace wingrock::cli
