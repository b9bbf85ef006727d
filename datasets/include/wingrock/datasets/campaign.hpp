#pragma once
// The campaign store: one HDF5 file per test campaign (wind tunnel or CFD), holding records of four
// kinds, each with its conditions, time histories (or point tables) and provenance. Schema documented
// and versioned in docs/campaign-format.md (kCampaignSchemaVersion); every reader checks the version.
//
// Units are SI and angles radians everywhere in memory and in the file (the manifest's *_deg keys are
// converted on import). Columns are named; the required ones per kind:
//   static : phi, Cl            one static point per row (a phi sweep at fixed alpha, or single points)
//   forced : t, phi, Cl         phi(t) = phi0 + amplitude sin(2 pi f t); optional p (rad/s)
//   rotary : omega, Cl          conical rotation rate about the velocity vector (rad/s)
//   free   : t, phi, Cl         free-to-roll history; optional p (rad/s)
// Any further column (Cm, Cn, CL, ...) is kept. Time columns are strictly increasing.

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wingrock::datasets {

inline constexpr int kCampaignSchemaVersion = 1;
inline constexpr std::string_view kCampaignSchemaName = "wingrock-campaign";

enum class RecordKind { static_points, forced, rotary, free };
std::string_view to_string(RecordKind kind);                       // "static", "forced", "rotary", "free"
std::optional<RecordKind> parse_record_kind(std::string_view text);  // inverse; nullopt if unknown
// The columns a record of `kind` must have (see the table above), in that order.
std::vector<std::string_view> required_record_columns(RecordKind kind);

inline constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

// Flow and rig conditions of one record. NaN = not given (Mach, Re, chord, inertia are optional; the
// rest are required and checked by validate()).
struct RecordConditions {
  double alpha = kUnknown;           // rad, sting pitch angle
  double speed = kUnknown;           // m/s, V
  double density = kUnknown;         // kg/m^3
  double mach = kUnknown;            // -
  double reynolds = kUnknown;        // - (based on chord)
  double span = kUnknown;            // m, b: rolling-moment reference length, also in p_hat = p b / (2 V)
  double area = kUnknown;            // m^2, S
  double chord = kUnknown;           // m
  double inertia = kUnknown;         // kg m^2, Ixx of the rig (needed for free records)
  double inertia_nondim = kUnknown;  // I* = Ixx / (rho S (b/2)^3) when given (seed 002 non-dimensional form)
};

// The prescribed motion of a forced record.
struct ForcedMotion {
  double phi0 = 0.0;       // rad, mean roll angle
  double amplitude = 0.0;  // rad, > 0
  double frequency = 0.0;  // Hz, > 0
};

struct Provenance {
  std::string source;          // "experiment", "fullorder", "synthetic", ...
  std::string citation;        // the experiment's citation, when an experiment
  std::string solver_version;  // e.g. "wingrock 0.1.0" when computed
  std::string case_toml;       // resolved case file, when computed
  std::string original_file;   // the imported file (path as given in the manifest), when imported
  // Wall seconds the producing computation took (for a fullorder unsteady run: its time steps, summed
  // over resumed parts; a precursor excluded); NaN when not known. Not a result: runs of the same case
  // differ in it, so store comparisons ignore it.
  double compute_seconds = kUnknown;
};

struct Column {
  std::string name;
  std::vector<double> values;
  std::string unit;  // "s", "rad", "rad/s", "1" ...
};

struct Record {
  std::string name;  // unique within the campaign; letters, digits, '_', '-', '.'
  RecordKind kind = RecordKind::static_points;
  RecordConditions conditions;
  std::optional<ForcedMotion> forced;  // present exactly when kind == forced
  std::vector<Column> columns;         // all of equal length
  Provenance provenance;

  bool has_column(std::string_view column_name) const;
  // Throws std::out_of_range naming the record and the column when absent.
  const std::vector<double>& column(std::string_view column_name) const;
  std::size_t size() const { return columns.empty() ? 0 : columns.front().values.size(); }

  // Empty when the record is complete and consistent; else the first violated constraint, naming the
  // record and the field ("record 'x': column 't' is not strictly increasing at row 17").
  std::string validate() const;
};

struct Campaign {
  std::string description;
  std::string created_by;     // the program that wrote it, e.g. "wingrock 0.1.0 import"
  std::string source;         // campaign-wide provenance: "experiment", "synthetic", ... (may be empty)
  std::string citation;       // campaign-wide citation (may be empty)
  std::vector<Record> records;
  std::string manifest_toml;  // the resolved manifest it was imported from (empty if built otherwise)

  const Record* find(std::string_view record_name) const;
};

class CampaignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes the whole campaign atomically (temporary file + rename; nothing at `path` changes on failure).
// Validates every record first; throws CampaignError naming the record on an invalid one, and on
// duplicate names. Histories are chunked and deflate-compressed.
void write_campaign(const std::filesystem::path& path, const Campaign& campaign);

// Reads a campaign file. Throws CampaignError naming the file and the object when it is not a wingrock
// campaign, has an unsupported schema version, or a record is malformed.
Campaign read_campaign(const std::filesystem::path& path);

// A record's identity without its histories, for listing large stores.
struct RecordSummary {
  std::string name;
  RecordKind kind;
  RecordConditions conditions;
  std::optional<ForcedMotion> forced;
  std::size_t samples = 0;
  std::vector<std::string> column_names;
};
std::vector<RecordSummary> list_records(const std::filesystem::path& path);

}  // namespace wingrock::datasets
