#include "wingrock/interrupt_guard.hpp"

#include <atomic>
#include <csignal>

namespace wingrock::cli {

namespace {
std::atomic<bool> g_interrupted{false};
int g_depth = 0;  // guards alive (construction and destruction happen on the main thread)
extern "C" void on_interrupt(int) { g_interrupted = true; }
}  // namespace

InterruptGuard::InterruptGuard() {
  if (g_depth++ == 0) g_interrupted = false;
  previous_int_ = std::signal(SIGINT, on_interrupt);
  previous_term_ = std::signal(SIGTERM, on_interrupt);
}

InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
  --g_depth;
}

bool InterruptGuard::requested() { return g_interrupted.load(); }

}  // namespace wingrock::cli
