#pragma once
// A campaign file (docs/commands/campaign.md) and its expansion into cases.
//
// A campaign is one base case (a `wingrock solve` case file: mesh family, flow, numerics) and named sets
// of cases, each set a product of value lists. Expansion is deterministic: every case gets a name built
// from its values and set ("static_a20_p-5"), and the text of a complete case file (the base case with
// the set's values written into it), so any case can be rerun alone with `wingrock solve` and gives the
// same result. Set kinds:
//   static   theta_deg x phi_deg: a steady solve of the wing at sting pitch theta rolled by phi, posed
//            through the free stream (docs/conventions.md: tan alpha = tan theta cos phi,
//            sin beta = sin theta sin phi) — exact for a rolled rigid wing in a uniform stream.
//   forced   theta_deg x phi0_deg x amplitude_deg x frequency_Hz: the base case's motion node `node` gets
//            the fourier law phi = phi0 + amplitude sin(2 pi f t), cycles x steps_per_cycle steps;
//   free     theta_deg x phi0_deg: the node becomes free_roll released at phi0 (inertia, friction,
//            coupling from the set), for duration_s (or the base case's steps);
//   rotary   theta_deg x omega_hat: constant_rate about the free-stream direction at Omega b / (2 V).
// The unsteady kinds need an unsteady base case ([time], [motion.<node>]; set.<name>.base_case may name
// another one than campaign.base_case); the node keeps its parent, axis and origin, its law is replaced.

#include <filesystem>
#include <string>
#include <vector>

#include "wingrock/option_table.hpp"

namespace wingrock::cli {

const OptionTable& campaign_options();
std::string campaign_file_reference();  // the Markdown reference of the campaign file

struct CampaignCase {
  std::string name;       // unique; letters, digits, '_', '-', '.'
  std::string set;        // the [set.<name>] it came from
  std::string kind;       // "static", ...
  double theta = 0.0;     // rad, sting pitch
  double phi = 0.0;       // rad, roll angle (static)
  std::string case_toml;  // the complete case file
  // Forced and free cases with settle_steps > 0: the precursor run (the wing held at the case's start
  // angle, settle.toml in the case folder, run into settle/) whose flow the case starts from
  // (case_toml has time.initial_state = "settle/checkpoint.h5"); empty = an impulsive start.
  std::string settle_toml;
  std::int64_t priority = 0;  // set.<name>.priority: higher starts first
  double cost = 1.0;      // relative cost estimate (largest first within one priority)
};

struct CampaignPlan {
  std::filesystem::path file;       // the campaign file
  std::filesystem::path directory;  // output folder (campaign.directory, relative to the file)
  std::string description;
  std::filesystem::path base_case;  // resolved path
  std::string resolved_toml;        // the resolved campaign file
  std::vector<CampaignCase> cases;  // in expansion order (sets in file order, values in list order)
  std::string source = "fullorder";  // the store's provenance source ("model" for the model executor)
};

// Loads, checks and expands a campaign file. Throws UsageError naming the file, line and key (unknown
// keys, empty value lists, a base case that does not load, duplicate case names).
// `extra_sets`: TOML text of further [set.<name>] tables read as if appended to the file (the adaptive
// mode's generated rounds; relative paths in them are taken from the file's folder).
CampaignPlan load_campaign(const std::filesystem::path& file, const std::string& extra_sets = {});

}  // namespace wingrock::cli
