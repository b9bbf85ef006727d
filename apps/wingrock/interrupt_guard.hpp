#pragma once
// InterruptGuard: while it lives, SIGINT/SIGTERM only raise a flag that a long run polls between its
// iterations or steps, so it can stop cleanly with its last good state saved (then exit 1). The previous
// handlers come back when the guard ends. Guards nest: only the outermost clears the flag, so a signal
// that reaches an inner run (one case of a campaign) is still seen by the outer loop after that run ends.

namespace wingrock::cli {

class InterruptGuard {
 public:
  InterruptGuard();  // the outermost guard clears the flag
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  static bool requested();  // a signal arrived since the newest guard was made

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

}  // namespace wingrock::cli
