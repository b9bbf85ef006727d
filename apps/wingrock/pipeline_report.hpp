#pragma once
// The pipeline report: ONE static HTML file that opens without a server — every figure a PNG data URI
// (base64), the cross-check table (ROM vs the store's coupled-CFD free-to-roll records vs cited reference
// values), the headline numbers with their sigma, the resolved pipeline file and the provenance.
// A figure whose PNG is missing is shown as a "not available" note and counted in figures_missing.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wingrock::cli {

struct ReportFigure {
  std::string caption;
  std::filesystem::path png;
};

struct ReportStage {
  std::string name, status, fingerprint;
};

struct ReportInput {
  std::string title, pipeline_source, resolved_pipeline, store, store_fingerprint, command_line, version;
  std::string campaign_source, campaign_citation, family;
  nlohmann::json uncertainty, hopf_points, predictions, cfd_free;
  nlohmann::json cross_check;  // {cycles, comparison}: cfd_cross_check.hpp
  bool free_records_held_out = false;  // the identify stage did not fit the store's free records
  std::vector<ReportStage> stages;
  std::string reference_file, reference_text;  // empty = no reference data
  std::vector<ReportFigure> figures;
};

struct ReportOutput {
  int figures_embedded = 0, figures_missing = 0;
};

std::string base64_encode(const std::string& bytes);
std::string html_escape(const std::string& text);
// Writes the report atomically.
ReportOutput write_report(const ReportInput& in, const std::filesystem::path& html);

}  // namespace wingrock::cli
