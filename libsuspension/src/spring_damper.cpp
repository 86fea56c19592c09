#include "hdi/suspension/spring_damper.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hdi/core/error.hpp"

namespace hdi::suspension {

namespace {
void require(std::vector<std::string>& e, bool ok, const char* field, double v, const char* range) {
  if (!ok) e.push_back(fmt::format("{} = {} must be {}", field, v, range));
}
Eigen::MatrixXd diag3(double a, double b, double c) { return Eigen::Vector3d(a, b, c).asDiagonal(); }
}  // namespace

std::vector<std::string> SpringDamperParams::validate() const {
  std::vector<std::string> e;
  require(e, mass > 0 && std::isfinite(mass), "mass", mass, "> 0 [kg]");
  require(e, pitch_inertia > 0 && std::isfinite(pitch_inertia), "pitch_inertia", pitch_inertia, "> 0 [kg m^2]");
  require(e, roll_inertia > 0 && std::isfinite(roll_inertia), "roll_inertia", roll_inertia, "> 0 [kg m^2]");
  require(e, preload >= 0 && std::isfinite(preload), "preload", preload, ">= 0 [N]");
  require(e, vertical_stiffness >= 0, "vertical_stiffness", vertical_stiffness, ">= 0 [N/m]");
  require(e, pitch_stiffness >= 0, "pitch_stiffness", pitch_stiffness, ">= 0 [N m/rad]");
  require(e, roll_stiffness >= 0, "roll_stiffness", roll_stiffness, ">= 0 [N m/rad]");
  require(e, vertical_damping >= 0, "vertical_damping", vertical_damping, ">= 0 [N s/m]");
  require(e, pitch_damping >= 0, "pitch_damping", pitch_damping, ">= 0 [N m s/rad]");
  require(e, roll_damping >= 0, "roll_damping", roll_damping, ">= 0 [N m s/rad]");
  require(e, std::isfinite(static_pitch), "static_pitch", static_pitch, "finite [rad]");
  require(e, std::isfinite(static_roll), "static_roll", static_roll, "finite [rad]");
  for (const auto& s : newmark.validate()) e.push_back("newmark." + s);
  return e;
}

static SpringDamperParams checked(SpringDamperParams p) {
  if (auto e = p.validate(); !e.empty()) {
    std::string s;
    for (const auto& x : e) s += (s.empty() ? "" : "; ") + x;
    throw ConfigError("SpringDamperParams: " + s);
  }
  return p;
}

// Unknowns (z, p - psa, r - rsa): linear with constant stiffness, so one NewmarkIntegrator does it.
SpringDamperSuspension::SpringDamperSuspension(SpringDamperParams params)
    : p_(checked(params)),
      integ_(diag3(p_.mass, p_.pitch_inertia, p_.roll_inertia),
             diag3(p_.vertical_damping, p_.pitch_damping, p_.roll_damping),
             diag3(p_.vertical_stiffness, p_.pitch_stiffness, p_.roll_stiffness), p_.newmark) {
  set_state(0, p_.static_pitch, p_.static_roll, 0, 0, 0);
}

Eigen::VectorXd SpringDamperSuspension::external(const SliderLoads& loads) const {
  // base acceleration: inertia -m a on the rigid slider at its centre of mass (no moment)
  return Eigen::Vector3d(loads.slider[idx(SliderDof::Z)] - p_.preload - p_.mass * loads.base_acceleration,
                         loads.slider[idx(SliderDof::Pitch)],
                         loads.slider[idx(SliderDof::Roll)]);
}

void SpringDamperSuspension::set_state(double z, double pitch, double roll, double vz, double vp, double vr,
                                       const SliderLoads& loads) {
  integ_.set_state(Eigen::Vector3d(z, pitch - p_.static_pitch, roll - p_.static_roll), Eigen::Vector3d(vz, vp, vr),
                   external(loads));
}

StepReport SpringDamperSuspension::step(const SliderLoads& loads, double dt) {
  integ_.step(external(loads), dt);
  t_ += dt;
  return {};
}

SliderMotion SpringDamperSuspension::motion() const {
  SliderMotion m;
  const auto &u = integ_.u(), &v = integ_.v(), &a = integ_.a();
  const std::size_t map[3] = {idx(SliderDof::Z), idx(SliderDof::Pitch), idx(SliderDof::Roll)};
  for (int i = 0; i < 3; ++i) {
    m.displacement[map[i]] = u(i);
    m.velocity[map[i]] = v(i);
    m.acceleration[map[i]] = a(i);
  }
  m.displacement[idx(SliderDof::Pitch)] += p_.static_pitch;
  m.displacement[idx(SliderDof::Roll)] += p_.static_roll;
  return m;
}

std::array<double, 3> SpringDamperSuspension::suspension_load() const {
  const auto &u = integ_.u(), &v = integ_.v();
  return {-p_.preload - p_.vertical_stiffness * u(0) - p_.vertical_damping * v(0),
          -p_.pitch_stiffness * u(1) - p_.pitch_damping * v(1), -p_.roll_stiffness * u(2) - p_.roll_damping * v(2)};
}

}  // namespace hdi::suspension
