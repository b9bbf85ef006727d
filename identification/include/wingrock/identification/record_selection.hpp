#pragma once
// Which campaign records a fit uses: grouping by sting angle, the user's alpha filter and hold-out
// specifications, and the rig conditions the records share.
//
// Alpha matching: two sting angles are the same when they differ by at most kAlphaMatchToleranceDeg
// (1e-6 deg); a group's alpha is that of its first record in campaign order.
//
// Hold-out specifications (each selects records that are evaluated with the fitted model, not fitted):
//   NAME               the record of that name
//   frequency_hz=F     forced records with frequency F (relative difference <= 1e-9)
//   amplitude_deg=A    forced records with amplitude A deg (within 1e-6 deg)
//   alpha_deg=A        every record at sting angle A deg (the whole group: checked against the model
//                      interpolated in alpha from the other groups)
//   every=N            every N-th dynamic (forced or free) record of each group, in campaign order
//                      (the N-th, 2N-th, ...; N >= 2)
//   kind=K             every record of kind K (static, forced, rotary, free): kind=free keeps a CFD
//                      campaign's coupled free-to-roll releases an independent check of the model
// A specification that selects nothing is an error, so typing mistakes do not pass silently.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "wingrock/datasets/campaign.hpp"
#include "wingrock/rom/rig_parameters.hpp"

namespace wingrock::identification {

inline constexpr double kAlphaMatchToleranceDeg = 1e-6;

// A selection the campaign cannot satisfy (user input): what() is one line naming the option value
// and what is available.
class SelectionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct HoldoutSpec {
  enum class Kind { record, frequency, amplitude, alpha, every, record_kind };
  Kind kind = Kind::record;
  std::string text;    // as given
  std::string record;  // Kind::record
  double value = 0.0;  // frequency (Hz), amplitude (rad) or alpha (rad)
  int every = 0;       // Kind::every, >= 2
  datasets::RecordKind record_kind = datasets::RecordKind::free;  // Kind::record_kind
};

// Throws SelectionError naming the specification and the accepted forms when it is not one of them.
HoldoutSpec parse_holdout_spec(std::string_view text);

struct RecordGroup {
  double alpha = 0.0;                // rad
  std::vector<std::size_t> fit;      // indices into the records, campaign order
  std::vector<std::size_t> holdout;  // evaluated, not fitted (possibly every record of the group)
};

struct SelectionOptions {
  std::vector<double> alpha_deg;     // groups to keep (deg); empty = every group
  std::vector<std::string> holdout;  // specifications, see above
  // Record kinds the fit uses; the others are listed as ignored.
  std::vector<datasets::RecordKind> kinds = {datasets::RecordKind::static_points, datasets::RecordKind::forced,
                                             datasets::RecordKind::free};
};

struct RecordSelection {
  std::vector<RecordGroup> groups;   // alpha increasing
  std::vector<std::size_t> ignored;  // records of other kinds or of alphas not asked for

  std::vector<std::size_t> fit_records() const;      // every group's, alpha order
  std::vector<std::size_t> holdout_records() const;  // every group's, alpha order
};

// Distinct sting angles (rad, increasing; merged within kAlphaMatchToleranceDeg) of the records.
std::vector<double> distinct_alphas(std::span<const datasets::Record> records);

// Applies options to the records. Throws SelectionError: an --alpha value that no record has (listing
// the campaign's alphas), a bad or empty hold-out specification, a record name that is not a record of
// the selection, no records of the wanted kinds at all.
RecordSelection select_records(std::span<const datasets::Record> records, const SelectionOptions& options);

// The rig the records describe: inertia, span, area, density and speed from their conditions (friction
// 0, the default Coulomb rate scale). Records that leave a value NaN are skipped for it; two records
// that differ (relative difference > 1e-9) are an error naming both, the value and the records; a
// value that no record gives is an error naming it. A value that none of `indices` gives is taken from
// the `fallback` records (the same rig's other records, e.g. a CFD campaign's free-to-roll releases carry
// the inertia its forced oscillations do not), with the same consistency check among them.
rom::RigParameters common_rig(std::span<const datasets::Record> records, std::span<const std::size_t> indices,
                              std::span<const std::size_t> fallback = {});

}  // namespace wingrock::identification
