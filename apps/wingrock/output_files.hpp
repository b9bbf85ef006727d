#pragma once
// Atomic outputs. Nothing a command writes becomes visible until the computation has succeeded and the
// whole output is complete: single files are written to a temporary sibling and renamed; an --out
// folder is filled in a hidden staging folder next to it and moved into place by commit().

#include <filesystem>
#include <string>

namespace wingrock::cli {

// Writes `content` to `path` atomically (temporary sibling + rename). Throws std::runtime_error.
void write_text_atomically(const std::filesystem::path& path, const std::string& content);
// The bytes of a file written so (or any file); empty when it is missing or unreadable.
std::string read_text(const std::filesystem::path& path);

// Checks, before any computation, that `path` can later be written as a file (its directory exists
// and it is not a directory). Throws UsageError naming `option`.
void check_output_file(const std::filesystem::path& path, const std::string& option);
// Checks that `path` is usable as an output folder (absent, or a directory). Throws UsageError.
void check_output_folder(const std::filesystem::path& path, const std::string& option);

class OutputStage {
 public:
  // Creates the staging folder "<parent>/.<name>.tmp-<pid>-<n>" (and missing parents of `target`).
  explicit OutputStage(std::filesystem::path target);
  ~OutputStage();  // removes the staging folder unless committed
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;

  const std::filesystem::path& staging() const { return staging_; }
  std::filesystem::path file(const std::string& name) const { return staging_ / name; }
  const std::filesystem::path& target() const { return target_; }

  // Absent target: the staging folder is renamed onto it (one atomic step). Existing target folder:
  // each staged file is renamed into it (each replacement atomic); wingrock outputs of an earlier run
  // that this run did not produce (results.h5, summary.json, the known plot names) are removed, other
  // files there are kept.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace wingrock::cli
