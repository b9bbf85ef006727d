#pragma once
// The adaptive campaign (docs/commands/campaign.md, "Adaptive mode"): the ROM chooses the next cases
// until the predicted wing-rock onset (the Hopf alpha of the equilibrium phi = 0) is known to a requested
// sigma. Turned on by an [adaptive] table in the campaign file (its keys are declared here and validated
// with the rest of the file; being part of the campaign file they are stored in the resolved campaign, in
// DIR/campaign.toml and in the store's manifest, so a rerun cannot silently run another loop).
//
// The loop, round n = 0, 1, 2, ... (round 0 = the campaign's own sets):
//   1. run the cases of the campaign plus the sets of DIR/adaptive/round-1..n.toml with the existing
//      runner (complete cases skipped, interrupted ones resumed) and write DIR/campaign.h5;
//   2. evaluate: `wingrock identify --model lag` on the store (DIR/adaptive/eval-<n>/model.toml), then the
//      linearised propagation of the fit covariance to the Hopf alpha (pipeline_uncertainty.hpp):
//      alpha_H +- sigma; per alpha group k its share of sigma^2, g_k^T Sigma_k g_k / sigma^2;
//   3. stop when sigma <= target_sigma_deg ("target_reached"), when n = max_rounds ("round_limit"), when
//      there is no Hopf point in [from_deg, to_deg] ("no_hopf");
//   4. else decide round n+1 by the rules below; stop when they choose nothing ("nothing_to_add") or
//      when the campaign would then exceed max_cases cases ("case_budget"), writing nothing; else write
//      DIR/adaptive/round-<n+1>.json (the decision with the reason of every set) and then
//      DIR/adaptive/round-<n+1>.toml (the sets, campaign-file syntax), both atomically, and loop.
// Rules (templates: the first static set's phi list and base case, the first forced set's node, base
// case, phi0, amplitude and frequency lists, cycles and steps per cycle):
//   (a) alpha nodes where the static table is sparse: on each side s = -1, +1 of alpha_H, when the
//       nearest node on that side is farther than max(2 k sigma, min_node_spacing_deg), a new node at
//       alpha_H + s max(k sigma, min_node_spacing_deg) (rounded to alpha_resolution_deg; nodes much closer
//       than sigma would make the linearised sigma meaningless; none within min_node_spacing_deg / 2 of
//       an existing node) gets a static set (template phi list) and a
//       forced set (template amplitudes x frequencies), so the lag fit has a complete group there;
//   (b) frequency where the lag model is least certain: the nodes_per_round existing nodes with the
//       largest share of sigma^2 (shares >= 1 %) each get a forced set (template amplitudes) at the
//       frequencies_per_node candidate frequencies not yet run at that node (a deterministic CFD case
//       repeated adds nothing) with the largest prediction variance J Sigma_k J^T of the lag model's
//       small-amplitude response H(f) = S (1 - i w tau2) / (1 + i w tau1) + i w Clp b / (2V), w = 2 pi f,
//       S the static slope at phi = 0 from the two table nodes around it, J = d(Re H, Im H)/d(tau1, tau2,
//       Clp, those two nodes) (variance = trace of the 2 x 2 covariance of (Re H, Im H)).
// Round files are the record: a round whose .toml exists is never decided again, so a rerun after
// kill -9 (at any moment) repeats the same rounds and resumes the interrupted cases. Evaluations are
// cached in DIR/adaptive/eval-<n>/ under a fingerprint of the plan's case files. DIR/adaptive/log.json
// holds every round (cases, alpha_H, sigma, shares, decision, chosen sets with reasons) and the stop.
// Serial only in this version (under an MPI launcher: a UsageError), since the ranks' shared case
// counter is not reset between rounds. The pitchfork alpha is not tracked (the lag model of a symmetric
// static table has none on phi = 0).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "wingrock/command_context.hpp"
#include "wingrock/option_table.hpp"

namespace wingrock::cli {

// Declares the adaptive.* keys in the campaign file's table (called from campaign_plan.cpp).
void declare_adaptive_options(OptionTable& table);
// Without adaptive.target_sigma_deg: refuses any other adaptive.* key given, and drops their defaults so
// a plain campaign's resolved file shows no [adaptive] table (called from load_campaign).
void check_adaptive_keys(ResolvedOptions& options);

struct AdaptiveOptions {
  double target_sigma_deg = 0.1;      // deg, > 0: stop when sigma(alpha_H) <= this
  int max_rounds = 6;                 // generated rounds, >= 0
  int max_cases = 400;                // cases of the whole campaign (own + generated), >= 1
  double from_deg = 15.0, to_deg = 35.0;  // deg, the Hopf search range (to > from)
  double k_sigma = 1.0;               // new nodes at alpha_H +- k sigma, > 0
  double alpha_resolution_deg = 0.05; // deg, > 0: new node angles are multiples of it
  double min_node_spacing_deg = 0.25; // deg, >= 0
  int nodes_per_round = 2;            // nodes refined by rule (b) per round, >= 0
  std::vector<double> frequencies_Hz; // candidates of rule (b), each > 0; empty: 8 log-spaced over the template's
  int frequencies_per_node = 2;       // rule (b): new frequencies per refined node and round, >= 1
  double fd_relative_step = 1e-3;     // sensitivity step (x standard error), as uncertainty.fd_relative_step
  std::string executor = "cfd";       // "cfd" | "model"
  std::filesystem::path model;        // executor = "model": the model file (resolved)
  double model_noise_cl = 0.0;        // executor = "model": noise standard deviation (Cl units)
  std::uint64_t model_seed = 1;       // executor = "model"

  std::string validate() const;  // empty when valid; else the key and the violated constraint
};

// True when the campaign file has an [adaptive] table (adaptive.target_sigma_deg given).
bool adaptive_requested(const std::filesystem::path& campaign_file);
// Reads the [adaptive] table. Throws UsageError naming the file, line and key.
AdaptiveOptions read_adaptive_options(const std::filesystem::path& campaign_file);

struct AdaptiveChosenSet {
  std::string set;    // set name in the round file ("r2_forced_a25")
  std::string kind;   // static | forced
  double theta_deg = 0.0;
  std::vector<double> values;  // static: phi_deg; forced: frequency_Hz
  int cases = 0;
  std::string reason;
};

struct AdaptiveRound {
  int round = 0;                  // 0: the campaign's own sets
  int cases = 0;                  // cases in the campaign after this round's sets
  double hopf_deg = 0.0, sigma_deg = 0.0;   // NaN when no Hopf point
  std::vector<double> node_alpha_deg, node_share;  // alpha groups and their share of sigma^2
  std::string decision;           // "continue" or the stop reason
  std::vector<AdaptiveChosenSet> next;       // the sets of round + 1 (when "continue")
  bool decided_before = false;    // the next round's file existed (a resumed loop)
};

struct AdaptiveSummary {
  std::vector<AdaptiveRound> rounds;
  std::string stop_reason;        // target_reached | round_limit | case_budget | no_hopf | nothing_to_add
  double hopf_deg = 0.0, sigma_deg = 0.0;
  int cases = 0;
  std::filesystem::path store, log;
};

// Runs the loop for `campaign_file` into `dir`. Throws UsageError for bad input, std::runtime_error when a
// case fails or the run is interrupted (complete cases and decided rounds are kept; rerun to resume).
AdaptiveSummary run_adaptive_campaign(const std::filesystem::path& campaign_file, const std::filesystem::path& dir,
                                      const CommandContext& context);

// `wingrock campaign CAMPAIGN.toml [--out DIR] [--json FILE]` for a campaign with an [adaptive] table.
// Exit codes: 0 a clean stop (target reached, round limit, case budget, no Hopf point, nothing to add: the
// output, the log and --json say which), 1 a case failed or the run was interrupted, 2 bad input.
int run_adaptive_campaign_command(const std::string& campaign_file, const std::string& out, const std::string& json_file,
                                  const CommandContext& context);

}  // namespace wingrock::cli
