#pragma once
// The pipeline's cross-check of the ROM against the store's coupled-CFD free-to-roll records.
//
// A CFD release runs a few cycles, too few to settle on its limit cycle, so each alpha's free records are
// reduced together: the growth per cycle against amplitude from their extrema (pooled over the releases of
// that alpha; identification/free_roll_growth.hpp), whose zero is the CFD limit cycle (amplitude +- sigma,
// period) and whose sign at the smallest amplitude says whether the equilibrium decays or grows. The ROM
// side is the settled attractor of the ROM released at the same conditions (the predict stage's long runs).
//
//   cfd_limit_cycles(store)  -> [{alpha_deg, records, pairs: [{record, t_s, amplitude_deg, growth_per_cycle,
//                                 period_s}], releases: [{record, phi0_deg, duration_s, compute_seconds}], verdict, equilibrium ("decays"/"grows"), amplitude_deg,
//                                 amplitude_sigma_deg, period_s, period_sigma_s, frequency_hz, degree,
//                                 amplitude_min_deg, amplitude_max_deg, growth_at_min, growth_at_max}]
//   compare_with_rom(cycles, predictions, onset_alpha_deg, tolerances) -> {rows: [...], onset: {...},
//                                 speed: [{record, cfd_seconds, cfd_duration_s, rom_seconds, rom_duration_s,
//                                          ratio_per_simulated_second}]}
//
// Every number is computed from the records; nothing is looked up.

#include <string>

#include <nlohmann/json.hpp>

#include "wingrock/datasets/campaign.hpp"

namespace wingrock::cli {

// The release angle of a free record (deg): for a wingrock run the free-roll node's theta0_deg of the case
// file stored with it (its history starts one step after the release); otherwise its first phi, rounded to
// 1e-6 deg (the CSV's printing noise off, so the ROM release at the same condition matches it and has a
// readable name).
double release_angle_deg(const datasets::Record& free_record);

// Per alpha (records within 1e-6 deg) of the store's free records with at least one growth pair.
nlohmann::json cfd_limit_cycles(const datasets::Campaign& store);

struct CrossCheckTolerances {
  double amplitude = 0.15;  // relative, ROM vs CFD limit-cycle amplitude (issue 6)
  double frequency = 0.10;  // relative
};

// Rows per CFD alpha: the CFD verdict and cycle; the ROM predictions at that alpha (`predictions` of the
// run summary: alpha_deg, phi0_deg, amplitude_deg, frequency_hz, attractor), the ROM cycle chosen as the
// limit-cycle prediction closest in amplitude to the CFD cycle; relative errors and pass flags where the
// CFD shows a cycle. `onset`: the ROM onset alpha (`onset_alpha_deg`, NaN when none) against the CFD:
// bracketed when every CFD alpha below it decays at small amplitude and every one above grows. `speed`:
// per CFD release with a ROM release at the same alpha and phi0 (its `integration_s`, `duration_s`), the
// CFD run's compute_seconds against the ROM's, per simulated second.
nlohmann::json compare_with_rom(const nlohmann::json& cycles, const nlohmann::json& predictions, double onset_alpha_deg,
                                const CrossCheckTolerances& tolerances = {});

// The comparison in a few lines for the terminal: per CFD alpha its verdict and cycle beside the ROM's
// (relative errors), the onset bracket, and the range of the speed ratios.
std::string cross_check_headline(const nlohmann::json& comparison);

// A matplotlib script: growth per cycle against amplitude per alpha (CFD pairs, the fit's zero with its
// sigma, the ROM cycle amplitude); argv: cross_check.json, output PNG.
extern const char* const kGrowthPlotScript;

}  // namespace wingrock::cli
