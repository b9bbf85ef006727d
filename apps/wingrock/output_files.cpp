#include "wingrock/output_files.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include "wingrock/command_context.hpp"
#include "wingrock/datasets/result_writer.hpp"

namespace wingrock::cli {

namespace fs = std::filesystem;

void write_text_atomically(const fs::path& path, const std::string& content) {
  const fs::path temporary = datasets::temporary_sibling(path);
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw std::runtime_error(path.string() + ": cannot create the temporary file " + temporary.string());
    stream << content;
    stream.flush();
    if (!stream) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw std::runtime_error(path.string() + ": write failed");
    }
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error(path.string() + ": cannot move the file into place: " + error.message());
  }
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void check_output_file(const fs::path& path, const std::string& option) {
  if (path.empty()) throw UsageError(option + ": expected a file name, got an empty string");
  std::error_code error;
  if (fs::is_directory(path, error)) throw UsageError(option + ": '" + path.string() + "' is a directory, expected a file");
  const fs::path directory = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(directory, error))
    throw UsageError(option + ": directory '" + directory.string() + "' does not exist");
}

void check_output_folder(const fs::path& path, const std::string& option) {
  if (path.empty()) throw UsageError(option + ": expected a folder name, got an empty string");
  std::error_code error;
  if (fs::exists(path, error) && !fs::is_directory(path, error))
    throw UsageError(option + ": '" + path.string() + "' exists and is not a directory");
}

OutputStage::OutputStage(fs::path target) : target_(std::move(target)) {
  while (target_.has_filename() == false && target_.has_parent_path() && target_ != target_.parent_path())
    target_ = target_.parent_path();  // "dir/" -> "dir"
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  fs::create_directories(parent);
  staging_ = datasets::temporary_sibling(target_);
  fs::create_directory(staging_);
}

OutputStage::~OutputStage() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void OutputStage::commit() {
  if (committed_) throw std::runtime_error(target_.string() + ": output already committed");
  std::error_code error;
  if (!fs::exists(target_, error)) {
    fs::rename(staging_, target_, error);
    if (!error) {
      committed_ = true;
      return;
    }
    fs::create_directories(target_);  // lost a race or cannot rename: fall through to per-file moves
  }
  // Outputs of an earlier wingrock run that this run did not make (e.g. plots, now --no-plots) would
  // be stale next to the new results: remove them. Other files in the folder are the user's: kept.
  for (const char* name : {"results.h5", "summary.json", "time_history.csv", "time_history.png", "time_history.svg",
                           "phase_portrait.png", "phase_portrait.svg", "bifurcation_diagram.png",
                           "bifurcation_diagram.svg", "two_parameter.png", "two_parameter.svg", "basins.png",
                           "basins.svg"}) {
    if (!fs::exists(staging_ / name, error) && fs::is_regular_file(target_ / name, error)) fs::remove(target_ / name);
  }
  for (const auto& entry : fs::directory_iterator(staging_)) {
    const fs::path destination = target_ / entry.path().filename();
    if (fs::is_directory(destination, error)) fs::remove_all(destination);
    fs::rename(entry.path(), destination);
  }
  fs::remove_all(staging_);
  committed_ = true;
}

}  // namespace wingrock::cli
