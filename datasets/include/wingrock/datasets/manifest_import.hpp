#pragma once
// Import of experiment or external CFD data: a TOML manifest describing CSV files (format in
// docs/campaign-format.md, keys declared once in manifest_keys.cpp). Columns are SI with angles in
// radians; the manifest's *_deg keys are degrees and are converted.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "wingrock/datasets/campaign.hpp"

namespace wingrock::datasets {

// Any problem with a manifest or a CSV file it names. what() reads "FILE:LINE: message" (LINE omitted
// when the problem has no single line, e.g. a missing key).
class ImportError : public std::runtime_error {
 public:
  ImportError(std::string file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

// Reads the manifest and every CSV it names (paths relative to the manifest). Throws ImportError for a
// malformed manifest (unknown or missing key, wrong type, inconsistent record: forced keys on a static
// record, ...) and malformed CSV (missing required column, non-numeric cell, NaN/Inf, wrong cell count,
// empty record, non-monotone time), naming file and line.
Campaign import_manifest(const std::filesystem::path& manifest_path);

// A forced record whose phi column disagrees with its declared motion: half the range of phi differs
// from the amplitude, or its mid-range from phi0, by more than `relative_tolerance` x amplitude
// (independent of the time origin of the data). Empty when consistent or not a forced record. A
// manifest amplitude in the wrong unit would otherwise corrupt every derivative (Cl_beta = Cls / amplitude).
std::string forced_motion_mismatch(const Record& record, double relative_tolerance = 0.05);

// Key reference of manifests in Markdown, generated from the single declaration of the keys;
// docs/campaign-format.md contains it verbatim (a test checks).
std::string manifest_reference_markdown();

}  // namespace wingrock::datasets
