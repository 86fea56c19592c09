#pragma once
/// \file Common interface of every suspension model: loads on the slider and tab in, slider motion out.
///
/// Conventions (all models, docs/suspension.md): SI units; the suspension frame has x along the load beam from
/// the mount toward the L/UL tab, y lateral, z normal to the disk pointing away from it. Slider DOFs are
/// ordered x, y, z, roll (about x), pitch (about y), yaw (about z). Slider z is a displacement from the model's
/// reference position; pitch and roll are reported as absolute angles (the static angles included).
#include <array>
#include <string>

namespace hdi::suspension {

/// Index of a slider degree of freedom in the 6-vectors below.
enum class SliderDof : int { X = 0, Y = 1, Z = 2, Roll = 3, Pitch = 4, Yaw = 5 };

/// Index of a slider DOF as a size_t for std::array access.
constexpr std::size_t idx(SliderDof d) { return static_cast<std::size_t>(d); }

/// External loads at the end of a time step (air bearing, asperity contact, impact, ramp).
struct SliderLoads {
  std::array<double, 6> slider{};  ///< forces [N] along x, y, z and moments [N m] about x, y, z on the slider
  double tab_force = 0.0;          ///< vertical force on the L/UL tab [N], +z (models with a prescribed tab ignore it)
  /// Shock: acceleration of the drive base along +z [m/s^2]. Every model moves in relative coordinates (its
  /// displacements are measured from the base, which carries the mount and the ramp), so the base acceleration
  /// acts as the inertia load -M e_z a on the structure (e_z the rigid translation along z).
  double base_acceleration = 0.0;
};

/// Motion of the slider and of the L/UL tab.
struct SliderMotion {
  std::array<double, 6> displacement{};  ///< [m] for x, y, z; [rad] for roll, pitch, yaw
  std::array<double, 6> velocity{};      ///< [m/s], [rad/s]
  std::array<double, 6> acceleration{};  ///< [m/s^2], [rad/s^2]
  double tab_z = 0.0;                    ///< vertical displacement of the L/UL tab [m]
  double tab_vz = 0.0;                   ///< vertical velocity of the L/UL tab [m/s]
};

/// Outcome of one time step.
enum class StepStatus { Ok, NotConverged };

/// Printable name of a StepStatus.
const char* to_string(StepStatus s);

/// Report of one step: status, number of sub-steps taken (step reduction) and of contact iterations.
struct StepReport {
  StepStatus status = StepStatus::Ok;
  int substeps = 1;        ///< sub-steps the step was split into (state switches, contact step reduction)
  int iterations = 0;      ///< active-set iterations summed over sub-steps
  std::string message;     ///< empty when Ok
};

/// A suspension model that advances in time under given loads.
class Suspension {
 public:
  virtual ~Suspension() = default;
  /// Advances by dt [s] with the loads acting at the end of the step (implicit integration).
  virtual StepReport step(const SliderLoads& loads, double dt) = 0;
  /// Current motion of the slider and tab.
  virtual SliderMotion motion() const = 0;
  /// Current time [s].
  virtual double time() const = 0;
};

/// Name and version of this library, e.g. "hdi::suspension 0.2.0".
const char* library_version();

}  // namespace hdi::suspension
