// Cooperative interruption: the flag that signal handlers set and the solvers' loops poll.
#include <catch2/catch.hpp>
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
  install_interrupt_handlers();
  std::raise(SIGINT);
  const bool requested = interrupt_requested();
  const int signal = interrupt_signal();
  clear_interrupt();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  CHECK(requested);
  CHECK(signal == SIGINT);
  try {
    throw Interrupted(SIGINT);
  } catch (const Interrupted& e) {
    CHECK(e.exit_status() == 130);
  }
}
