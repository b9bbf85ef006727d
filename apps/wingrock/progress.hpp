#pragma once
// Progress display on stderr: messages and "done / total" counters with an ETA, rate-limited so long
// runs print a line every `interval` seconds. Silent when quiet.

#include <chrono>
#include <ostream>
#include <string>

namespace wingrock::cli {

// "42 s", "3 min 07 s", "1.5 h"; "?" when not finite.
std::string format_duration(double seconds);
double seconds_since(std::chrono::steady_clock::time_point t0);

class Progress {
 public:
  Progress(std::ostream& err, bool quiet, std::string label, double interval_seconds = 1.0);

  void message(const std::string& text);
  // Prints "label: done/total (pct%), elapsed, ETA" at most once per interval, and always at the end.
  void count(int done, int total);

 private:
  std::ostream& err_;
  bool quiet_;
  std::string label_;
  double interval_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace wingrock::cli
