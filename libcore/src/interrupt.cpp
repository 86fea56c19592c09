#include "hdi/core/interrupt.hpp"

#include <atomic>
#include <algorithm>
#include <csignal>
#include <cstdio>

namespace hdi::core {

namespace {
// Lock-free atomics are async-signal-safe. -1: no request; 0: requested by code; > 0: the signal.
std::atomic<int> pending{-1};
static_assert(std::atomic<int>::is_always_lock_free);

std::string describe(int signal) {
  switch (signal) {
    case SIGINT: return "interrupted (SIGINT)";
    case SIGTERM: return "interrupted (SIGTERM)";
    case 0: return "interrupted";
    default: return "interrupted (signal " + std::to_string(signal) + ")";
  }
}

extern "C" void on_signal(int signal) {
  int none = -1;
  if (!pending.compare_exchange_strong(none, signal)) {  // a second signal: the default action, now
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}
}  // namespace

Interrupted::Interrupted(int signal, std::string message)
    : signal_(signal), message_(message.empty() ? describe(signal) : std::move(message)) {}

void install_interrupt_handlers() {
  // A signal that was ignored when the program started (SIGINT of a job that a shell script put in the background)
  // stays ignored, as a program's caller expects.
  for (int s : {SIGINT, SIGTERM})
    if (std::signal(s, on_signal) == SIG_IGN) std::signal(s, SIG_IGN);
}

void request_interrupt(int signal) noexcept {
  int none = -1;
  pending.compare_exchange_strong(none, signal < 0 ? 0 : signal);
}

bool interrupt_requested() noexcept { return pending.load(std::memory_order_relaxed) >= 0; }

int interrupt_signal() noexcept { return std::max(pending.load(), 0); }

void clear_interrupt() noexcept { pending.store(-1); }

void end_by_signal(int signal) {
  std::fflush(stdout);
  std::fflush(stderr);
  if (signal <= 0) return;
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

void check_interrupt() {
  const int s = pending.load(std::memory_order_relaxed);
  if (s >= 0) throw Interrupted(s);
}

}  // namespace hdi::core
