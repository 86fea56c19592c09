#include "hdi/simulation/lul_structure.hpp"

#include "hdi/core/error.hpp"

namespace hdi::simulation {
using suspension::idx;
using suspension::SliderDof;

suspension::MultiStateParams multistate_params(const DynamicCase& c) {
  if (!c.load_unload) throw ConfigError("multistate_params: the case has no Dynamic Load/Unload section");
  const auto& l = *c.load_unload;
  suspension::MultiStateParams p;
  p.mass = c.mass, p.pitch_inertia = c.pitch_inertia, p.roll_inertia = c.roll_inertia;
  p.preload = c.load;
  p.vertical_stiffness = c.vertical_stiffness, p.pitch_stiffness = c.pitch_stiffness;
  p.roll_stiffness = c.roll_stiffness;
  p.vertical_damping = c.vertical_damping, p.pitch_damping = c.pitch_damping, p.roll_damping = c.roll_damping;
  p.static_pitch = c.static_pitch, p.static_roll = c.static_roll;
  p.states = l.states;
  p.ramp = l.mode == LulMode::Load     ? suspension::RampMotion::Load
           : l.mode == LulMode::Unload ? suspension::RampMotion::Unload
                                       : suspension::RampMotion::Fixed;
  p.speed = l.speed;
  p.initial_acceleration = l.acceleration;
  return p;
}

MultiStateStructure::MultiStateStructure(suspension::MultiStateSuspension model, double reference_spacing)
    : model_(std::move(model)), z_ref_(reference_spacing) {}

std::array<double, 3> MultiStateStructure::of(const suspension::MultiStateSuspension& m, double z_ref) {
  const auto mo = m.motion();
  return {z_ref + mo.displacement[idx(SliderDof::Z)], mo.displacement[idx(SliderDof::Pitch)],
          mo.displacement[idx(SliderDof::Roll)]};
}

suspension::SliderLoads MultiStateStructure::loads_of(const std::array<double, 3>& f) {
  suspension::SliderLoads l;
  l.slider[idx(SliderDof::Z)] = f[0];
  l.slider[idx(SliderDof::Pitch)] = f[1];
  l.slider[idx(SliderDof::Roll)] = f[2];
  return l;
}

std::array<double, 3> MultiStateStructure::trial(const std::array<double, 3>& forces, double dt) const {
  auto copy = model_;  // a few hundred bytes: the trial leaves the model as it is
  (void)copy.step(loads_of(forces), dt);
  return of(copy, z_ref_);
}

std::array<double, 9> MultiStateStructure::step_matrix(double dt) const {
  const Eigen::Matrix3d s = model_.step_matrix(dt);
  std::array<double, 9> out{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(3 * i + k)] = s(i, k);
  return out;
}

void MultiStateStructure::commit(const std::array<double, 3>& forces, double dt) {
  last_ = model_.step(loads_of(forces), dt);
}

std::array<double, 3> MultiStateStructure::displacement() const { return of(model_, z_ref_); }

std::array<double, 3> MultiStateStructure::velocity() const {
  const auto mo = model_.motion();
  return {mo.velocity[idx(SliderDof::Z)], mo.velocity[idx(SliderDof::Pitch)], mo.velocity[idx(SliderDof::Roll)]};
}

std::array<double, 3> MultiStateStructure::acceleration() const {
  const auto mo = model_.motion();
  return {mo.acceleration[idx(SliderDof::Z)], mo.acceleration[idx(SliderDof::Pitch)],
          mo.acceleration[idx(SliderDof::Roll)]};
}

}  // namespace hdi::simulation
