#include "wingrock/import_command.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include <nlohmann/json.hpp>

#include "wingrock/cli.hpp"
#include "wingrock/datasets/campaign.hpp"
#include "wingrock/datasets/manifest_import.hpp"
#include "wingrock/model_setup.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/progress.hpp"
#include "wingrock/provenance.hpp"

namespace wingrock::cli {

using nlohmann::json;

CLI::App* add_import_command(CLI::App& app, ImportSettings& s) {
  CLI::App* cmd = app.add_subcommand(
      "import", "Read the CSV files a TOML manifest describes into one campaign store (HDF5, docs/campaign-format.md)");
  cmd->add_option("MANIFEST", s.manifest, "manifest (TOML); CSV paths in it are relative to it")->required();
  cmd->add_option("--out", s.out, "campaign file to write (.h5), replaced atomically")->required();
  cmd->add_option("--json", s.json, "write the summary (records with kind, alpha, samples, columns) to this file");
  return cmd;
}

namespace {

std::string summary_table(const datasets::Campaign& campaign) {
  std::size_t width = 4;
  for (const auto& r : campaign.records) width = std::max(width, r.name.size());
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %-6s  %9s  %8s  %s\n", static_cast<int>(width), "name", "kind",
                "alpha deg", "samples", "columns");
  out += line;
  for (const auto& r : campaign.records) {
    std::string columns;
    for (const auto& c : r.columns) columns.append(columns.empty() ? "" : ",").append(c.name);
    std::snprintf(line, sizeof line, "%-*s  %-6s  %9.4g  %8zu  %s\n", static_cast<int>(width), r.name.c_str(),
                  std::string(datasets::to_string(r.kind)).c_str(), r.conditions.alpha * kDegPerRad, r.size(),
                  columns.c_str());
    out += line;
  }
  return out;
}

}  // namespace

int run_import(const ImportSettings& s, const CommandContext& context) {
  check_output_file(s.out, "--out");
  if (!s.json.empty()) check_output_file(s.json, "--json");
  Progress progress(context.err, context.quiet, "import");

  datasets::Campaign campaign;
  try {
    campaign = datasets::import_manifest(s.manifest);
  } catch (const datasets::ImportError& e) {
    throw UsageError(e.what());  // already "FILE:LINE: message"
  }
  campaign.created_by = std::string("wingrock ") + WINGROCK_VERSION + " import";
  for (const auto& r : campaign.records)
    if (const auto mismatch = datasets::forced_motion_mismatch(r); !mismatch.empty())
      context.err << "wingrock: warning: " << mismatch << "\n";
  std::size_t samples = 0;
  for (const auto& r : campaign.records) samples += r.size();
  progress.message("read " + std::to_string(campaign.records.size()) + " records, " + std::to_string(samples) +
                   " samples");

  json summary;
  summary["campaign"] = s.out;
  summary["manifest"] = s.manifest;
  summary["records"] = json::array();
  for (const auto& r : campaign.records) {
    json columns = json::array();
    for (const auto& c : r.columns) columns.push_back(c.name);
    json record;
    record["name"] = r.name;
    record["kind"] = std::string(datasets::to_string(r.kind));
    record["alpha_deg"] = r.conditions.alpha * kDegPerRad;
    record["samples"] = r.size();
    record["columns"] = columns;
    summary["records"].push_back(record);
  }
  summary["command"] = "import";
  summary["command_line"] = context.command_line;
  summary["wingrock_version"] = WINGROCK_VERSION;
  const std::string summary_text = dump_json(summary);

  datasets::write_campaign(s.out, campaign);  // atomic: temporary sibling + rename
  if (!s.json.empty()) write_text_atomically(s.json, summary_text);
  context.out << summary_table(campaign);
  context.out << "wrote " << s.out << " (" << campaign.records.size() << " records)\n";
  return kExitSuccess;
}

}  // namespace wingrock::cli
