#pragma once
/// \file Shock and vibration excitation of the drive (L/UL/S simulator 5.1 section 5.2.8 shmod sttime pulsewid
/// magnitude tconst; CML Air 8.01 manual 4.5 shmode 5 = user table): base acceleration against time.
#include <string>
#include <vector>

#include "hdi/core/interpolation.hpp"

namespace hdi::disk {

/// shmod codes.
enum class ShockMode {
  None = 0,              ///< no shock
  HalfSine = 1,          ///< M sin(pi (t - t0) / T) for t0 <= t <= t0 + T
  Square = 2,            ///< M for t0 <= t < t0 + T
  Sinusoid = 3,          ///< M sin(pi (t - t0) / T) for t >= t0 (half period T, as the half-sine pulse)
  DecayingSinusoid = 4,  ///< M exp(-(t - t0) / tau) sin(pi (t - t0) / T) for t >= t0
  Table = 5              ///< user (time, acceleration) points joined linearly, zero outside the table
};

/// Name of a mode ("half-sine", ...).
const char* to_string(ShockMode mode);
/// Mode of a shmod code 0-5; throws ConfigError naming `field` otherwise.
ShockMode shock_mode_from_code(long code, const std::string& field);

/// Shock excitation parameters (SI: the legacy magnitude in G times units::standard_gravity).
struct ShockParams {
  ShockMode mode = ShockMode::None;  ///< shmod
  double start_time = 0.0;           ///< sttime: t0 [s]
  double pulse_width = 0.0;          ///< pulsewid: T, the pulse width or half period [s], > 0 for modes 1-4
  double magnitude = 0.0;            ///< magnitude: M [m/s^2]
  double time_constant = 0.0;        ///< tconst: decay time tau [s], > 0 for mode 4
  std::vector<double> table_times;          ///< mode 5: times [s], strictly increasing, at least 2
  std::vector<double> table_accelerations;  ///< mode 5: accelerations [m/s^2]
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// Base acceleration a(t) of the drive in the disk-normal direction and its time integral.
class Shock {
 public:
  Shock() = default;
  /// Throws ConfigError listing every problem of invalid params.
  explicit Shock(ShockParams params);
  const ShockParams& params() const noexcept { return p_; }
  /// Acceleration [m/s^2] at time t [s].
  double acceleration(double t) const;
  /// Acceleration in G (standard gravity) at time t.
  double acceleration_g(double t) const;
  /// Velocity change: the exact integral of the acceleration from -infinity to t [m/s].
  double velocity_change(double t) const;

 private:
  ShockParams p_;
  core::LinearTable table_;
};

/// Reads a user shock table: lines "time [s] acceleration [G]" (no header), returned in SI; throws InputError
/// naming file, line and field for fewer than 2 points, non-numbers or times that do not increase.
ShockParams read_shock_table(const std::string& path);

}  // namespace hdi::disk
