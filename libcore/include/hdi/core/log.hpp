#pragma once
/// \file Logging and progress interfaces: libraries never print; callers inject these.
#include <string_view>

namespace hdi::core {

/// Severity of a log message.
enum class LogLevel { Debug, Info, Warning, Error };

/// Receives messages from the libraries; the default implementation discards them.
class Logger {
 public:
  virtual ~Logger() = default;
  virtual void log(LogLevel level, std::string_view message) = 0;
  void warn(std::string_view message) { log(LogLevel::Warning, message); }
  void info(std::string_view message) { log(LogLevel::Info, message); }
};

/// A logger that drops everything.
class NullLogger final : public Logger {
 public:
  void log(LogLevel, std::string_view) override {}
};

/// Receives progress of long computations; returning false asks the computation to stop early.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// \param done work units finished, \param total work units in all (0 if unknown).
  virtual bool progress(double done, double total, std::string_view stage) = 0;
};

/// The shared do-nothing logger.
Logger& null_logger();

}  // namespace hdi::core
