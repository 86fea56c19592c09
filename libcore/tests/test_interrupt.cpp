// Cooperative interruption: the flag that signal handlers set and the solvers' loops poll.
#include <catch2/catch.hpp>
#include <signal.h>

#include <csignal>
#include <string>

#include "hdi/core/error.hpp"
#include "hdi/core/interrupt.hpp"

using namespace hdi::core;

TEST_CASE("a requested interruption is thrown at the next poll point and not before", "[core][interrupt]") {
  clear_interrupt();
  CHECK_FALSE(interrupt_requested());
  CHECK_NOTHROW(check_interrupt());
  request_interrupt();
  CHECK(interrupt_requested());
  CHECK(interrupt_signal() == 0);
  CHECK_THROWS_AS(check_interrupt(), Interrupted);
  CHECK_THROWS_AS(check_interrupt(), Interrupted);  // it stays pending until cleared
  clear_interrupt();
  CHECK_NOTHROW(check_interrupt());
}

TEST_CASE("an interruption is not an hdi::Error, so handlers of a run's errors let it through", "[core][interrupt]") {
  clear_interrupt();
  request_interrupt(SIGTERM);
  bool as_error = false, as_interrupt = false;
  try {
    try {
      check_interrupt();
    } catch (const hdi::Error&) {
      as_error = true;
    }
  } catch (const Interrupted& e) {
    as_interrupt = true;
    CHECK(e.signal() == SIGTERM);
    CHECK(e.exit_status() == 128 + SIGTERM);
    CHECK(std::string(e.what()).find("SIGTERM") != std::string::npos);
  }
  clear_interrupt();
  CHECK_FALSE(as_error);
  CHECK(as_interrupt);
}

TEST_CASE("the first request wins: a later one does not change the pending signal", "[core][interrupt]") {
  clear_interrupt();
  request_interrupt(SIGINT);
  request_interrupt(SIGTERM);
  CHECK(interrupt_signal() == SIGINT);
  clear_interrupt();
}

TEST_CASE("SIGINT with the handlers installed sets the flag and the process goes on", "[core][interrupt]") {
  clear_interrupt();
  // the dispositions this process was started with are restored afterwards; SIG_DFL first, since a SIGINT ignored
  // at start (a background job of a script) stays ignored by design
  struct sigaction old_int {}, old_term {}, dfl {};
  dfl.sa_handler = SIG_DFL;
  sigaction(SIGINT, &dfl, &old_int);
  sigaction(SIGTERM, &dfl, &old_term);
  install_interrupt_handlers();
  std::raise(SIGINT);
  const bool requested = interrupt_requested();
  const int signal = interrupt_signal();
  clear_interrupt();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  CHECK(requested);
  CHECK(signal == SIGINT);
  try {
    throw Interrupted(SIGINT);
  } catch (const Interrupted& e) {
    CHECK(e.exit_status() == 130);
  }
}

TEST_CASE("a SIGINT ignored when the handlers are installed stays ignored", "[core][interrupt]") {
  clear_interrupt();
  struct sigaction old_int {}, ign {};
  ign.sa_handler = SIG_IGN;
  sigaction(SIGINT, &ign, &old_int);
  install_interrupt_handlers();
  std::raise(SIGINT);  // ignored: neither a request nor the end of the process
  const bool requested = interrupt_requested();
  struct sigaction now {};
  sigaction(SIGINT, nullptr, &now);
  const bool still_ignored = now.sa_handler == SIG_IGN;
  sigaction(SIGINT, &old_int, nullptr);
  std::signal(SIGTERM, SIG_DFL);
  clear_interrupt();
  CHECK_FALSE(requested);
  CHECK(still_ignored);
}
