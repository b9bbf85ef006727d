#include "wingrock/progress.hpp"

#include <cmath>
#include <cstdio>

namespace wingrock::cli {

std::string format_duration(double seconds) {
  char buffer[32];
  if (!std::isfinite(seconds)) return "?";
  if (seconds < 60) std::snprintf(buffer, sizeof buffer, "%.0f s", seconds);
  else if (seconds < 3600) std::snprintf(buffer, sizeof buffer, "%.0f min %02.0f s", std::floor(seconds / 60), std::fmod(seconds, 60));
  else std::snprintf(buffer, sizeof buffer, "%.1f h", seconds / 3600);
  return buffer;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Progress::Progress(std::ostream& err, bool quiet, std::string label, double interval_seconds)
    : err_(err), quiet_(quiet), label_(std::move(label)), interval_(interval_seconds),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

void Progress::message(const std::string& text) {
  if (quiet_) return;
  err_ << label_ << ": " << text << '\n' << std::flush;
}

void Progress::count(int done, int total) {
  if (quiet_ || total <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_print_).count();
  if (done < total && since_last < interval_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = static_cast<double>(done) / total;
  char line[160];
  if (done >= total) {
    std::snprintf(line, sizeof line, "%d/%d (100%%), %s", done, total, format_duration(elapsed).c_str());
  } else {
    const double eta = done > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::snprintf(line, sizeof line, "%d/%d (%d%%), ETA %s", done, total, static_cast<int>(100.0 * fraction),
                  done > 0 ? format_duration(eta).c_str() : "?");
  }
  err_ << label_ << ": " << line << '\n' << std::flush;
  last_print_ = now;
}

}  // namespace wingrock::cli
