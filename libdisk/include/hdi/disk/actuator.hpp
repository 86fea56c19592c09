#pragma once
/// \file Inline rotary actuator and track seek (dynamics.def iact xact dact vact ske, ra rif rof, nap tac aac):
/// radius, skew, polar position of the slider, its velocity and acceleration, the disk velocity seen at every
/// slider point, and the track.dat / actuator.dat record. Frame and signs: docs/disk.md "Kinematics".
#include <string>
#include <vector>

#include "hdi/disk/disk_speed.hpp"

namespace hdi::disk {

/// A 2-D vector in the slider frame (x leading -> trailing edge, y inner -> outer edge) [unit of the quantity].
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// Actuator geometry, initial state, flyable band and seek acceleration profile.
struct ActuatorParams {
  bool inline_actuator = false;  ///< iact: false = the slider stays at the reference radius and skew
  double arm_length = 0.0;       ///< xact: pivot to slider gravity centre [m], > 0 for an inline actuator
  double initial_angle = 0.0;    ///< dact: arm angle from the reference position at t = 0 [rad], + toward the ID
  double initial_velocity = 0.0; ///< vact: arm angular velocity at t = 0 [rad/s], + = slider moves OD -> ID
  double reference_radius = 0.0; ///< ra: radius of the gravity centre at the reference position [m], > 0
  /// ske as radians: geometric skew at the reference position; positive = air flows from the inner rail to the
  /// outer rail (dynamic simulator convention), |skew| < 90 deg.
  double reference_skew = 0.0;
  double inner_radius = 0.0;     ///< rif: smallest flyable radius of the gravity centre [m]
  double outer_radius = 0.0;     ///< rof: largest flyable radius [m], > inner_radius
  std::vector<double> seek_times;          ///< tac: seek profile times [s], strictly increasing
  std::vector<double> seek_accelerations;  ///< aac: arm angular acceleration [rad/s^2], + toward the ID
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// Actuator and slider kinematics at one instant.
struct ActuatorState {
  double time = 0.0;                  ///< [s]
  double angle = 0.0;                 ///< arm angle from the reference position, + toward the ID [rad]
  double angular_velocity = 0.0;      ///< [rad/s], + toward the ID
  double angular_acceleration = 0.0;  ///< [rad/s^2], + toward the ID
  double radius = 0.0;                ///< radius of the gravity centre [m]
  double radial_velocity = 0.0;       ///< d radius / dt [m/s] (track.dat column 3)
  double radial_acceleration = 0.0;   ///< d^2 radius / dt^2 [m/s^2] (track.dat column 4)
  double skew = 0.0;                  ///< geometric skew [rad], dynamic-simulator sign
  /// Angle of the gravity centre about the disk centre, measured in the disk rotation direction from its
  /// position at t = 0 [rad] (changes only while the arm moves).
  double polar_angle = 0.0;
  bool in_flyable_band = true;        ///< inner_radius <= radius <= outer_radius
};

/// Where the slider is over the disk at one instant: what the disk surface model needs.
struct SliderPose {
  double time = 0.0;         ///< [s] (flutter)
  double radius = 0.0;       ///< radius of the gravity centre [m]
  double skew = 0.0;         ///< geometric skew [rad], dynamic-simulator sign
  double polar_angle = 0.0;  ///< see ActuatorState::polar_angle [rad]
  double disk_angle = 0.0;   ///< disk rotation angle since t = 0 [rad] (DiskSpeed::angle)
  double centre_x = 0.0;     ///< gravity centre x in the slider frame (from the leading edge) [m]
  double centre_y = 0.0;     ///< gravity centre y in the slider frame (from the inner edge) [m]
};

/// Rotary inline actuator: closed-form geometry and exact integrals of the piecewise-linear seek profile.
class Actuator {
 public:
  /// Throws ConfigError listing every problem (including a start outside the flyable band).
  explicit Actuator(ActuatorParams params);
  const ActuatorParams& params() const noexcept { return p_; }
  /// Arm angle, its rates, radius, skew and polar angle at time t.
  ActuatorState state(double t) const;
  /// Throws ConfigError naming the time and radius if the gravity centre leaves [inner, outer] radius at any
  /// sample t = 0, dt, 2 dt, ..., t_end or at a seek profile point in [0, t_end].
  void check_flyable(double t_end, double dt) const;
  /// Velocity of the slider point at offset (dx, dy) from the gravity centre, slider frame [m/s].
  Vec2 point_velocity(const ActuatorState& s, double dx, double dy) const;
  /// Acceleration of the slider (or suspension) point at offset (dx, dy) from the gravity centre, slider frame
  /// [m/s^2]; the inertia force on a mass m there is -m times it.
  Vec2 point_acceleration(const ActuatorState& s, double dx, double dy) const;

 private:
  void geometry(double arm_angle, double& radius, double& skew, double& polar, double& dr_da,
                double& d2r_da2) const;
  ActuatorParams p_;
  std::vector<double> a1_, a2_;  // first and second integrals of the seek acceleration at the profile times
  double polar0_ = 0.0;          // lab polar angle of the gravity centre at t = 0
};

/// Velocity of the disk surface relative to the slider at slider-frame point (x, y) [m/s]:
/// omega (R cos s + (y - yc), R sin s - (x - xc)) minus the slider's own velocity there (docs/disk.md).
Vec2 disk_velocity(const SliderPose& pose, double omega, const Actuator* actuator, const ActuatorState* state,
                   double x, double y);

/// Pose for the disk surface model from the actuator state and the disk speed at s.time.
SliderPose slider_pose(const ActuatorState& s, const DiskSpeed& speed, double centre_x, double centre_y);

/// One line of track.dat (dynamic simulator) / actuator.dat (L/UL/S), in the files' units.
struct TrackRecord {
  double time = 0.0;             ///< [s]
  double radius = 0.0;           ///< [m]
  double velocity = 0.0;         ///< radial accessing velocity [m/s]
  double acceleration = 0.0;     ///< radial accessing acceleration [m/s^2]
  double skew_deg = 0.0;         ///< geometric skew [deg]
  double effective_skew_deg = 0.0;  ///< angle between the slider x axis and the relative disk velocity at the
                                    ///< gravity centre [deg]
  double rpm = 0.0;              ///< disk speed [rpm]
};

/// The track.dat record at time t.
TrackRecord track_record(const Actuator& actuator, const DiskSpeed& speed, double t);
/// Formats a record as the reference writes it: seven blank-separated numbers, no newline.
std::string format_track_line(const TrackRecord& r);

}  // namespace hdi::disk
