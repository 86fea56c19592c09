#pragma once
/// \file Disk angular speed against time (dynamics.def rpm, nvp, tvp vtd) and the disk rotation angle.
#include <string>
#include <vector>

namespace hdi::disk {

/// Disk speed input: a constant, or (time, speed) points joined linearly (dynamic manual 3.2.10).
struct DiskSpeedParams {
  double speed = 0.0;           ///< rpm of dynamics.def as angular speed [rad/s], >= 0; used when `times` is empty
  std::vector<double> times;    ///< tvp: profile times [s], strictly increasing
  std::vector<double> speeds;   ///< vtd as angular speeds [rad/s], >= 0 (0 allowed: take-off / landing)
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// Angular speed w(t) and rotation angle of the disk. Between profile points w is linear; before the first
/// and after the last point their speeds hold ("the value of velocity at the largest time will be used").
class DiskSpeed {
 public:
  DiskSpeed() = default;
  /// Throws ConfigError listing every problem of invalid params.
  explicit DiskSpeed(DiskSpeedParams params);
  /// Angular speed [rad/s] at time t [s].
  double omega(double t) const;
  /// Speed in revolutions per minute at time t.
  double rpm(double t) const;
  /// Rotation angle since t = 0, the exact integral of omega from 0 to t [rad].
  double angle(double t) const;
  const DiskSpeedParams& params() const noexcept { return p_; }

 private:
  double primitive(double t) const;  // integral of omega from times[0] (or 0) to t
  DiskSpeedParams p_;
  std::vector<double> cumulative_;  // primitive at each profile time
};

}  // namespace hdi::disk
