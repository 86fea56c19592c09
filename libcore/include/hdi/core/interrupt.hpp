#pragma once
/// \file Cooperative interruption of long runs (Ctrl-C, SIGTERM): a flag that signal handlers set and the solvers'
/// outer loops poll, so that a job can stop between two V-cycles, say where it stopped and keep what it wrote.
#include <exception>
#include <string>

namespace hdi::core {

/// Thrown at a poll point once an interruption was requested. Not an hdi::Error: the handlers that turn a run's
/// errors into a failed row must let it through to the job, which says where it stopped.
class Interrupted : public std::exception {
 public:
  explicit Interrupted(int signal, std::string message = {});
  const char* what() const noexcept override { return message_.c_str(); }
  int signal() const noexcept { return signal_; }  ///< the signal that asked for it (0: requested by code)
  /// The exit status a shell gives a process killed by the signal (128 + signal; 130 for SIGINT).
  int exit_status() const noexcept { return 128 + (signal_ > 0 ? signal_ : 2); }

 private:
  int signal_;
  std::string message_;
};

/// Installs handlers for SIGINT and SIGTERM (unless the signal was ignored at start) that request an interruption.
/// A second signal while one is pending ends the process at once (the default action), for a run whose current
/// step does not poll.
void install_interrupt_handlers();
/// Requests an interruption as the handler does (async-signal-safe); signal 0 means one asked for by code.
void request_interrupt(int signal = 0) noexcept;
/// True once an interruption was requested and not cleared.
bool interrupt_requested() noexcept;
/// The signal of the pending request (0 if none or requested by code).
int interrupt_signal() noexcept;
/// Withdraws a pending request (tests; a host program that handled it).
void clear_interrupt() noexcept;
/// The poll point: throws Interrupted if an interruption was requested.
void check_interrupt();
/// For a program's main, after it has said where it stopped: flushes stdout and stderr and ends the process by the
/// signal's default action, so that its parent sees it killed by the signal (a shell then stops a script's loop
/// as well, which it does not for an exit status of 130). Returns only for signal 0 or if the action did not end
/// the process.
void end_by_signal(int signal);

}  // namespace hdi::core
