#include "wingrock/datasets/campaign.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <set>
#include <sstream>
#include <utility>

#include "wingrock/datasets/h5_file.hpp"
#include "wingrock/datasets/result_writer.hpp"

namespace wingrock::datasets {

namespace {

constexpr std::array<std::pair<RecordKind, std::string_view>, 4> kKindNames{{
    {RecordKind::static_points, "static"},
    {RecordKind::forced, "forced"},
    {RecordKind::rotary, "rotary"},
    {RecordKind::free, "free"},
}};

// The conditions as (attribute name, member) pairs: the single list the writer and the reader share.
struct ConditionField {
  std::string_view attribute;
  double RecordConditions::*member;
};
constexpr std::array<ConditionField, 10> kConditionFields{{
    {"alpha", &RecordConditions::alpha},
    {"speed", &RecordConditions::speed},
    {"density", &RecordConditions::density},
    {"mach", &RecordConditions::mach},
    {"reynolds", &RecordConditions::reynolds},
    {"span", &RecordConditions::span},
    {"area", &RecordConditions::area},
    {"chord", &RecordConditions::chord},
    {"inertia", &RecordConditions::inertia},
    {"inertia_nondim", &RecordConditions::inertia_nondim},
}};

struct ProvenanceField {
  std::string_view attribute;
  std::string Provenance::*member;
};
constexpr std::array<ProvenanceField, 5> kProvenanceFields{{
    {"source", &Provenance::source},
    {"citation", &Provenance::citation},
    {"solver_version", &Provenance::solver_version},
    {"case_toml", &Provenance::case_toml},
    {"original_file", &Provenance::original_file},
}};

std::vector<std::string_view> required_columns(RecordKind kind) {
  switch (kind) {
    case RecordKind::static_points: return {"phi", "Cl"};
    case RecordKind::forced: return {"t", "phi", "Cl"};
    case RecordKind::rotary: return {"omega", "Cl"};
    case RecordKind::free: return {"t", "phi", "Cl"};
  }
  return {};
}

std::size_t minimum_rows(RecordKind kind) {
  return kind == RecordKind::forced || kind == RecordKind::free ? 3 : 1;
}

bool valid_name(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

std::string record_path(const std::string& name) { return "/records/" + name; }

}  // namespace

std::string_view to_string(RecordKind kind) {
  for (const auto& [k, name] : kKindNames)
    if (k == kind) return name;
  return "unknown";
}

std::optional<RecordKind> parse_record_kind(std::string_view text) {
  for (const auto& [kind, name] : kKindNames)
    if (name == text) return kind;
  return std::nullopt;
}

std::vector<std::string_view> required_record_columns(RecordKind kind) { return required_columns(kind); }

bool Record::has_column(std::string_view column_name) const {
  return std::any_of(columns.begin(), columns.end(), [&](const Column& c) { return c.name == column_name; });
}

const std::vector<double>& Record::column(std::string_view column_name) const {
  for (const auto& c : columns)
    if (c.name == column_name) return c.values;
  throw std::out_of_range("record '" + name + "': no column '" + std::string(column_name) + "'");
}

std::string Record::validate() const {
  const std::string where = "record '" + name + "': ";
  if (!valid_name(name))
    return where + "the name must be non-empty and use only letters, digits, '_', '-', '.'";

  // Columns: names, required set, lengths, values.
  std::set<std::string_view> seen;
  for (const auto& c : columns) {
    if (!valid_name(c.name))
      return where + "column name '" + c.name + "' must be non-empty and use only letters, digits, '_', '-', '.'";
    if (!seen.insert(c.name).second) return where + "column '" + c.name + "' appears twice";
  }
  for (const auto required : required_columns(kind))
    if (!has_column(required))
      return where + "a " + std::string(to_string(kind)) + " record needs column '" + std::string(required) + "'";
  const std::size_t rows = size();
  for (const auto& c : columns)
    if (c.values.size() != rows)
      return where + "column '" + c.name + "' has " + std::to_string(c.values.size()) + " rows, column '" +
             columns.front().name + "' has " + std::to_string(rows);
  if (rows < minimum_rows(kind))
    return where + "a " + std::string(to_string(kind)) + " record needs at least " +
           std::to_string(minimum_rows(kind)) + " rows, it has " + std::to_string(rows);
  for (const auto& c : columns)
    for (std::size_t i = 0; i < rows; ++i)
      if (!std::isfinite(c.values[i]))
        return where + "column '" + c.name + "' is not finite at row " + std::to_string(i);
  if (has_column("t")) {
    const auto& t = column("t");
    for (std::size_t i = 1; i < rows; ++i)
      if (!(t[i] > t[i - 1])) return where + "column 't' is not strictly increasing at row " + std::to_string(i);
  }

  // Conditions.
  const auto& k = conditions;
  if (!std::isfinite(k.alpha)) return where + "condition 'alpha' must be given (finite, rad)";
  const std::array<std::pair<std::string_view, double>, 4> required_positive{
      {{"speed", k.speed}, {"density", k.density}, {"span", k.span}, {"area", k.area}}};
  for (const auto& [field, value] : required_positive)
    if (!(std::isfinite(value) && value > 0))
      return where + "condition '" + std::string(field) + "' must be given and > 0 (it is " + format_number(value) + ")";
  const std::array<std::pair<std::string_view, double>, 5> optional_positive{{{"mach", k.mach},
                                                                              {"reynolds", k.reynolds},
                                                                              {"chord", k.chord},
                                                                              {"inertia", k.inertia},
                                                                              {"inertia_nondim", k.inertia_nondim}}};
  for (const auto& [field, value] : optional_positive)
    if (!std::isnan(value) && !(std::isfinite(value) && value > 0))
      return where + "condition '" + std::string(field) + "' must be > 0 when given (it is " + format_number(value) + ")";
  if (kind == RecordKind::free && std::isnan(k.inertia))
    return where + "a free record needs condition 'inertia' (kg m^2)";

  // Forced motion.
  if (kind == RecordKind::forced) {
    if (!forced) return where + "a forced record needs its forced motion (phi0, amplitude, frequency)";
    if (!std::isfinite(forced->phi0)) return where + "forced 'phi0' must be finite";
    if (!(std::isfinite(forced->amplitude) && forced->amplitude > 0))
      return where + "forced 'amplitude' must be > 0 (it is " + format_number(forced->amplitude) + ")";
    if (!(std::isfinite(forced->frequency) && forced->frequency > 0))
      return where + "forced 'frequency' must be > 0 (it is " + format_number(forced->frequency) + ")";
  } else if (forced) {
    return where + "only forced records have a forced motion (this one is " + std::string(to_string(kind)) + ")";
  }
  return {};
}

const Record* Campaign::find(std::string_view record_name) const {
  for (const auto& r : records)
    if (r.name == record_name) return &r;
  return nullptr;
}

void write_campaign(const std::filesystem::path& path, const Campaign& campaign) {
  std::set<std::string_view> names;
  for (const auto& record : campaign.records) {
    if (const auto problem = record.validate(); !problem.empty())
      throw CampaignError(path.string() + ": " + problem);
    if (!names.insert(record.name).second)
      throw CampaignError(path.string() + ": record name '" + record.name + "' appears twice");
  }

  try {
    ResultWriter writer(path);
    H5File& file = writer.file();
    file.write_attribute("/", "schema", std::string(kCampaignSchemaName));
    file.write_attribute("/", "schema_version", static_cast<std::int64_t>(kCampaignSchemaVersion));
    file.write_attribute("/", "description", campaign.description);
    file.write_attribute("/", "created_by", campaign.created_by);
    file.write_attribute("/", "source", campaign.source);
    file.write_attribute("/", "citation", campaign.citation);
    file.write_attribute("/", "manifest_toml", campaign.manifest_toml);
    file.write_attribute("/", "record_count", static_cast<std::int64_t>(campaign.records.size()));
    // Groups are created explicitly so that they track creation order (records and columns keep theirs).
    file.create_group("/records");
    for (const auto& record : campaign.records) {
      const std::string group = record_path(record.name);
      file.create_group(group);
      file.write_attribute(group, "kind", std::string(to_string(record.kind)));
      file.write_attribute(group, "samples", static_cast<std::int64_t>(record.size()));
      for (const auto& field : kConditionFields) {
        const double value = record.conditions.*field.member;
        if (!std::isnan(value)) file.write_attribute(group, std::string(field.attribute), value);
      }
      if (record.forced) {
        file.write_attribute(group, "forced_phi0", record.forced->phi0);
        file.write_attribute(group, "forced_amplitude", record.forced->amplitude);
        file.write_attribute(group, "forced_frequency", record.forced->frequency);
      }
      for (const auto& field : kProvenanceFields)
        file.write_attribute(group, std::string(field.attribute), record.provenance.*field.member);
      if (!std::isnan(record.provenance.compute_seconds))
        file.write_attribute(group, "compute_seconds", record.provenance.compute_seconds);
      file.create_group(group + "/columns");
      for (const auto& column : record.columns) {
        const std::string dataset = group + "/columns/" + column.name;
        file.write(dataset, std::span<const double>(column.values));
        file.write_attribute(dataset, "unit", column.unit);
      }
    }
    writer.commit();
  } catch (const H5Error& error) {
    throw CampaignError(error.what());
  }
}

namespace {

std::string read_optional_string(const H5File& file, const std::string& object, const std::string& name) {
  return file.has_attribute(object, name) ? file.read_string_attribute(object, name) : std::string();
}

H5File open_campaign(const std::filesystem::path& path) {
  H5File file(path, H5File::Mode::read_only);
  const std::string where = path.string() + ": ";
  if (!file.has_attribute("/", "schema") || file.read_string_attribute("/", "schema") != kCampaignSchemaName)
    throw CampaignError(where + "not a wingrock campaign (root attribute 'schema' is not \"" +
                        std::string(kCampaignSchemaName) + "\")");
  if (!file.has_attribute("/", "schema_version"))
    throw CampaignError(where + "root attribute 'schema_version' is missing");
  const auto version = file.read_int64_attribute("/", "schema_version");
  if (version > kCampaignSchemaVersion)
    throw CampaignError(where + "schema version " + std::to_string(version) + " is newer than this wingrock supports (" +
                        std::to_string(kCampaignSchemaVersion) + ")");
  if (version < 1) throw CampaignError(where + "invalid schema version " + std::to_string(version));
  if (!file.is_group("/records")) throw CampaignError(where + "group '/records' is missing");
  return file;
}

// Everything of a record but its column values.
RecordSummary read_summary(const H5File& file, const std::filesystem::path& path, const std::string& name) {
  const std::string group = record_path(name);
  const std::string where = path.string() + ": " + group + ": ";
  if (!file.is_group(group)) throw CampaignError(where + "is not a group");
  RecordSummary summary;
  summary.name = name;
  if (!file.has_attribute(group, "kind")) throw CampaignError(where + "attribute 'kind' is missing");
  const auto kind_text = file.read_string_attribute(group, "kind");
  const auto kind = parse_record_kind(kind_text);
  if (!kind) throw CampaignError(where + "unknown record kind '" + kind_text + "'");
  summary.kind = *kind;
  for (const auto& field : kConditionFields) {
    const std::string attribute(field.attribute);
    if (file.has_attribute(group, attribute)) summary.conditions.*field.member = file.read_double_attribute(group, attribute);
  }
  if (file.has_attribute(group, "forced_phi0") || file.has_attribute(group, "forced_amplitude") ||
      file.has_attribute(group, "forced_frequency")) {
    for (const char* attribute : {"forced_phi0", "forced_amplitude", "forced_frequency"})
      if (!file.has_attribute(group, attribute))
        throw CampaignError(where + "attribute '" + attribute + "' is missing");
    summary.forced = ForcedMotion{file.read_double_attribute(group, "forced_phi0"),
                                  file.read_double_attribute(group, "forced_amplitude"),
                                  file.read_double_attribute(group, "forced_frequency")};
  }
  if (!file.has_attribute(group, "samples")) throw CampaignError(where + "attribute 'samples' is missing");
  const auto samples = file.read_int64_attribute(group, "samples");
  if (samples < 0) throw CampaignError(where + "attribute 'samples' is negative");
  summary.samples = static_cast<std::size_t>(samples);
  if (!file.is_group(group + "/columns")) throw CampaignError(where + "group 'columns' is missing");
  summary.column_names = file.children(group + "/columns");
  return summary;
}

}  // namespace

Campaign read_campaign(const std::filesystem::path& path) {
  try {
    const H5File file = open_campaign(path);
    Campaign campaign;
    campaign.description = read_optional_string(file, "/", "description");
    campaign.created_by = read_optional_string(file, "/", "created_by");
    campaign.source = read_optional_string(file, "/", "source");
    campaign.citation = read_optional_string(file, "/", "citation");
    campaign.manifest_toml = read_optional_string(file, "/", "manifest_toml");
    for (const auto& name : file.children("/records")) {
      auto summary = read_summary(file, path, name);
      const std::string group = record_path(name);
      Record record;
      record.name = name;
      record.kind = summary.kind;
      record.conditions = summary.conditions;
      record.forced = summary.forced;
      for (const auto& field : kProvenanceFields)
        record.provenance.*field.member = read_optional_string(file, group, std::string(field.attribute));
      if (file.has_attribute(group, "compute_seconds"))
        record.provenance.compute_seconds = file.read_double_attribute(group, "compute_seconds");
      for (const auto& column_name : summary.column_names) {
        const std::string dataset = group + "/columns/" + column_name;
        auto array = file.read_doubles(dataset);
        if (array.dims.size() != 1)
          throw CampaignError(path.string() + ": " + dataset + ": a column must be one-dimensional");
        record.columns.push_back(
            Column{column_name, std::move(array.values), read_optional_string(file, dataset, "unit")});
      }
      if (record.size() != summary.samples)
        throw CampaignError(path.string() + ": " + group + ": attribute 'samples' is " + std::to_string(summary.samples) +
                            " but the columns have " + std::to_string(record.size()) + " rows");
      if (const auto problem = record.validate(); !problem.empty())
        throw CampaignError(path.string() + ": " + problem);
      campaign.records.push_back(std::move(record));
    }
    return campaign;
  } catch (const H5Error& error) {
    throw CampaignError(error.what());
  }
}

std::vector<RecordSummary> list_records(const std::filesystem::path& path) {
  try {
    const H5File file = open_campaign(path);
    std::vector<RecordSummary> summaries;
    for (const auto& name : file.children("/records")) summaries.push_back(read_summary(file, path, name));
    return summaries;
  } catch (const H5Error& error) {
    throw CampaignError(error.what());
  }
}

}  // namespace wingrock::datasets
