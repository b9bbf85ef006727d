#pragma once
// Running a campaign: the case folders, completion, resumption, distribution over MPI ranks, and the
// campaign store assembled from the finished cases (design: docs/pipeline-design.md).
//
//   DIR/campaign.toml              the resolved campaign file
//   DIR/campaign.h5                the store: every finished case's records (static points of one set and
//                                  theta joined into one phi sweep), sorted by name; replaced atomically
//   DIR/cases/<name>/case.toml     the case as planned
//   DIR/cases/<name>/solve/        the solver's output folder (its checkpoint.h5 is where a rerun resumes)
//   DIR/cases/<name>/record.h5     the finished case (a one-record campaign file), written atomically
//   DIR/cases/<name>/failed.txt    why the case failed (skipped on reruns until removed)
//   DIR/campaign.lock              flock of the running campaign (rank 0): a second process is refused
//
// A case is complete when record.h5 reads back and case.toml equals the planned text; complete cases are
// skipped, a case with a solver checkpoint resumes from it (bit-identical to an uninterrupted run), anything
// else starts fresh (a changed plan discards the case's old folder). Every file is replaced by rename, so
// kill -9 at any moment loses at most one checkpoint interval of each running case and never leaves a
// partial store. Cases start in start_order. SIGINT/SIGTERM stop the running case at its next step (checkpoint kept) and start no other;
// run_campaign then throws. Ranks take cases from a shared counter (MpiSession::next_index) in start_order; only
// rank 0 writes campaign.h5. The store holds nothing that depends on which rank ran a case.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "wingrock/campaign_plan.hpp"
#include "wingrock/command_context.hpp"
#include "wingrock/datasets/campaign.hpp"
#include "wingrock/mpi_session.hpp"

namespace wingrock::cli {

// Runs one case in `case_dir` (which holds case.toml): the solver's output goes to case_dir/solve,
// resuming from its checkpoint when `resume`; returns the case's record(s). Throws on failure.
using CaseRunner = std::function<std::vector<datasets::Record>(const CampaignCase& c,
                                                               const std::filesystem::path& case_dir, bool resume)>;

// The runner of `wingrock solve` cases: a static case gives one static point (the store joins the points
// of a sweep); an unsteady case gives the record its solve wrote (forced, free, rotary).
CaseRunner solve_case_runner(const CommandContext& context);

struct CampaignRunSummary {
  int cases = 0;
  int completed_before = 0;  // skipped: already complete
  int ran = 0;               // run (or resumed) and completed now, over all ranks
  int failed = 0;            // over all ranks (this run and earlier ones)
  std::vector<std::string> failures;  // "name: reason", of the cases this rank met
};

bool case_complete(const CampaignCase& c, const std::filesystem::path& case_dir);

// The order cases start in (indices into plan.cases): higher set priority first, then the costliest, ties
// in plan order — the same list on every rank.
std::vector<std::size_t> start_order(const CampaignPlan& plan);

// Runs every incomplete case of `plan` into `dir` over the ranks of `mpi`; returns on every rank after
// all cases are done; rank 0 has written the store.
CampaignRunSummary run_campaign(const CampaignPlan& plan, const std::filesystem::path& dir, const CaseRunner& runner,
                                MpiSession& mpi, const CommandContext& context);

// The store from the cases of `plan` complete in `dir` (case_complete: a stale record is left out) in `dir` (static points of one set and theta joined, rows
// sorted by phi), written atomically to dir/campaign.h5. Returns the number of records.
std::size_t write_campaign_store(const CampaignPlan& plan, const std::filesystem::path& dir);

}  // namespace wingrock::cli
