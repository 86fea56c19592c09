#include "hdi/suspension/multistate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"

namespace hdi::suspension {

double ramp_travel(double t, double speed, double a0) {
  if (t <= 0.0) return 0.0;
  if (!(a0 > 0.0) || !std::isfinite(a0)) return speed * t;
  const double t1 = speed / a0;
  return t <= t1 ? 0.5 * a0 * t * t : speed * t - 0.5 * speed * speed / a0;
}

double ramp_speed(double t, double speed, double a0) {
  if (t < 0.0) return 0.0;
  if (!(a0 > 0.0) || !std::isfinite(a0)) return speed;
  return std::min(a0 * t, speed);
}

std::vector<std::string> MultiStateParams::validate() const {
  std::vector<std::string> e;
  auto req = [&e](bool ok, const char* f, double v, const char* range) {
    if (!ok) e.push_back(fmt::format("{} = {} must be {}", f, v, range));
  };
  req(mass > 0, "mass", mass, "> 0 [kg]");
  req(pitch_inertia > 0, "pitch_inertia", pitch_inertia, "> 0 [kg m^2]");
  req(roll_inertia > 0, "roll_inertia", roll_inertia, "> 0 [kg m^2]");
  req(preload >= 0, "preload", preload, ">= 0 [N]");
  req(vertical_stiffness >= 0, "vertical_stiffness", vertical_stiffness, ">= 0 [N/m]");
  req(pitch_stiffness >= 0, "pitch_stiffness", pitch_stiffness, ">= 0 [N m/rad]");
  req(roll_stiffness >= 0, "roll_stiffness", roll_stiffness, ">= 0 [N m/rad]");
  req(vertical_damping >= 0, "vertical_damping", vertical_damping, ">= 0 [N s/m]");
  req(pitch_damping >= 0, "pitch_damping", pitch_damping, ">= 0 [N m s/rad]");
  req(roll_damping >= 0, "roll_damping", roll_damping, ">= 0 [N m s/rad]");
  req(speed >= 0, "speed", speed, ">= 0 [m/s]");
  req(initial_acceleration >= 0, "initial_acceleration", initial_acceleration, ">= 0 [m/s^2]");
  if (max_events_per_step < 1) e.push_back(fmt::format("max_events_per_step = {} must be >= 1", max_events_per_step));
  if (states.empty() || states.size() > 4)
    e.push_back(fmt::format("states: {} contact states given, need 1..4 (N_Sta in [2, 5])", states.size()));
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto& s = states[i];
    if (!(s.lower_force < s.upper_force))
      e.push_back(fmt::format("states[{}] (state {}): f{}2 = {} N must be below f{}1 = {} N", i, i + 2, i + 2,
                              s.lower_force, i + 2, s.upper_force));
    if (i > 0) {
      const double a = states[i - 1].lower_force, b = s.upper_force;
      if (std::abs(a - b) > 1e-9 * std::max(std::abs(a), std::abs(b)))
        e.push_back(fmt::format("states[{}] (state {}): f{}1 = {} N must equal f{}2 = {} N of the previous state",
                                i, i + 2, i + 2, b, i + 1, a));
    }
    if (!s.stiffness.allFinite() || (s.stiffness - s.stiffness.transpose()).cwiseAbs().maxCoeff() >
                                        1e-6 * s.stiffness.cwiseAbs().maxCoeff())
      e.push_back(fmt::format("states[{}] (state {}): stiffness must be finite and symmetric", i, i + 2));
    else if (!(s.stiffness(0, 0) > 0) || Eigen::LDLT<Eigen::Matrix3d>(s.stiffness.bottomRightCorner<3, 3>()).info() !=
                                             Eigen::Success)
      e.push_back(fmt::format("states[{}] (state {}): stiffness needs K(1,1) > 0 and a regular slider block", i,
                              i + 2));
  }
  for (const auto& s : newmark.validate()) e.push_back("newmark." + s);
  return e;
}

namespace {
MultiStateParams checked(MultiStateParams p) {
  if (auto e = p.validate(); !e.empty()) {
    std::string s;
    for (const auto& x : e) s += (s.empty() ? "" : "; ") + x;
    throw ConfigError("MultiStateParams: " + s);
  }
  return p;
}
double direction(RampMotion m) { return m == RampMotion::Load ? -1.0 : m == RampMotion::Unload ? 1.0 : 0.0; }
}  // namespace

MultiStateSuspension::MultiStateSuspension(MultiStateParams params, const MultiStateInitial& init)
    : p_(checked(std::move(params))) {
  if (!(init.ramp_force >= 0)) throw ConfigError(fmt::format("MultiStateInitial: ramp_force = {} must be >= 0",
                                                             init.ramp_force));
  if (init.tab_on_ramp && p_.ramp == RampMotion::None)
    throw ConfigError("MultiStateInitial: tab_on_ramp needs a ramp (ramp != None)");
  q_ << 0.0, init.z, init.pitch - p_.static_pitch, init.roll - p_.static_roll;
  v_ << init.vz, init.vp, init.vr;
  if (init.slider_force_given)
    e_ << init.ramp_force, init.slider_force[0], init.slider_force[1], init.slider_force[2];
  else
    e_ << init.ramp_force, p_.preload + p_.vertical_stiffness * q_(1), p_.pitch_stiffness * q_(2),
        p_.roll_stiffness * q_(3);
  on_ramp_ = init.tab_on_ramp;
  ramp0_ = 0.0;
  contact_state_ = select_state(e_(1));
  const Eigen::Vector3d c(p_.vertical_damping, p_.pitch_damping, p_.roll_damping);
  const Eigen::Vector3d m(p_.mass, p_.pitch_inertia, p_.roll_inertia);
  a_ = (Eigen::Vector3d(init.loads[0], init.loads[1], init.loads[2]) - e_.tail<3>() - c.cwiseProduct(v_)).cwiseQuotient(m);
  tab_v_ = on_ramp_ ? direction(p_.ramp) * ramp_speed(0.0, p_.speed, p_.initial_acceleration) : 0.0;
}

int MultiStateSuspension::select_state(double fs) const {
  const int n = static_cast<int>(p_.states.size());
  for (int i = 0; i < n; ++i)
    if (fs > p_.states[static_cast<std::size_t>(i)].lower_force) return i;
  return n - 1;  // below every range: the last state (clamped)
}

double MultiStateSuspension::ramp_height() const {
  if (p_.ramp == RampMotion::None) return -std::numeric_limits<double>::infinity();
  return ramp0_ + direction(p_.ramp) * ramp_travel(t_, p_.speed, p_.initial_acceleration);
}

Eigen::Matrix3d MultiStateSuspension::slider_stiffness() const {
  if (on_ramp_) return p_.states[static_cast<std::size_t>(contact_state_)].stiffness.bottomRightCorner<3, 3>();
  return Eigen::Vector3d(p_.vertical_stiffness, p_.pitch_stiffness, p_.roll_stiffness).asDiagonal();
}

Eigen::Matrix3d MultiStateSuspension::step_matrix(double dt) const {
  const double b = p_.newmark.beta, g = p_.newmark.gamma;
  const Eigen::Vector3d m(p_.mass, p_.pitch_inertia, p_.roll_inertia);
  const Eigen::Vector3d c(p_.vertical_damping, p_.pitch_damping, p_.roll_damping);
  Eigen::Matrix3d s = slider_stiffness();
  s.diagonal() += m / (b * dt * dt) + c * (g / (b * dt));
  return s;
}

void MultiStateSuspension::advance(const Eigen::Vector3d& f_ext, double dt) {
  const Eigen::Matrix4d& k = p_.states[static_cast<std::size_t>(contact_state_)].stiffness;
  Eigen::Matrix3d kss;
  Eigen::Vector3d kst;
  double dzt_known = 0.0;
  if (on_ramp_) {
    kss = k.bottomRightCorner<3, 3>();
    kst = k.block<3, 1>(1, 0);
    const double t1 = t_ + dt;
    const double zr = ramp0_ + direction(p_.ramp) * ramp_travel(t1, p_.speed, p_.initial_acceleration);
    dzt_known = zr - q_(0);
  } else {
    kss = Eigen::Vector3d(p_.vertical_stiffness, p_.pitch_stiffness, p_.roll_stiffness).asDiagonal();
    kst.setZero();
  }
  const Eigen::MatrixXd m = Eigen::Vector3d(p_.mass, p_.pitch_inertia, p_.roll_inertia).asDiagonal();
  const Eigen::MatrixXd c = Eigen::Vector3d(p_.vertical_damping, p_.pitch_damping, p_.roll_damping).asDiagonal();
  const Eigen::MatrixXd kk = kss;
  // M a + C v + [E_s,n + Kss (q1 - q0) + Kst dzt] = F: a linear step with stiffness Kss and shifted force.
  const Eigen::Vector3d qs0 = q_.tail<3>();
  const Eigen::VectorXd f = f_ext - e_.tail<3>() + kss * qs0 - kst * dzt_known;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(newmark_effective_matrix(m, c, kk, dt, p_.newmark));
  Eigen::VectorXd u = qs0, v = v_, a = a_;
  newmark_update(m, c, lu, f, dt, p_.newmark, u, v, a);
  const Eigen::Vector3d dqs = u - qs0;
  double dzt = dzt_known;
  if (on_ramp_) {
    e_(0) += k(0, 0) * dzt + k.block<1, 3>(0, 1).dot(dqs);
  } else {
    dzt = -k.block<1, 3>(0, 1).dot(dqs) / k(0, 0);  // tab follows with zero force (static condensation)
  }
  e_.tail<3>() += kss * dqs + kst * dzt;
  q_(0) += dzt;
  tab_v_ = dzt / dt;
  q_.tail<3>() = u;
  v_ = v;
  a_ = a;
  t_ += dt;
}

StepReport MultiStateSuspension::step(const SliderLoads& loads, double dt) {
  if (!(dt > 0.0)) throw ConfigError(fmt::format("MultiStateSuspension::step: dt = {} must be > 0", dt));
  // base acceleration: inertia -m a on the rigid slider (the suspension is massless, the ramp moves with the base)
  const Eigen::Vector3d f(loads.slider[idx(SliderDof::Z)] - p_.mass * loads.base_acceleration,
                          loads.slider[idx(SliderDof::Pitch)],
                          loads.slider[idx(SliderDof::Roll)]);
  StepReport rep;
  rep.substeps = 0;
  double remaining = dt;
  const double t_end = t_ + dt;
  for (int events = 0;; ++events) {
    // Trial of the remaining interval in the current state.
    const auto saved_q = q_;
    const auto saved_v = v_, saved_a = a_;
    const auto saved_e = e_;
    const double saved_t = t_, saved_tv = tab_v_;
    advance(f, remaining);
    ++rep.substeps;
    const auto& st = p_.states[static_cast<std::size_t>(contact_state_)];
    const int n = static_cast<int>(p_.states.size());
    double frac = 2.0;
    enum { None, Down, Up, LeaveRamp, Land } ev = None;
    auto consider = [&](double f0v, double f1v, double threshold, decltype(ev) kind) {
      const double s = (threshold - f0v) / (f1v - f0v);
      if (s < frac) frac = std::clamp(s, 0.0, 1.0), ev = kind;
    };
    if (e_(1) <= st.lower_force && contact_state_ < n - 1) consider(saved_e(1), e_(1), st.lower_force, Down);
    if (e_(1) > st.upper_force && contact_state_ > 0) consider(saved_e(1), e_(1), st.upper_force, Up);
    if (on_ramp_ && e_(0) < 0.0) consider(saved_e(0), e_(0), 0.0, LeaveRamp);
    if (!on_ramp_ && p_.ramp != RampMotion::None) {
      const double g0 = saved_q(0) - (ramp0_ + direction(p_.ramp) * ramp_travel(saved_t, p_.speed,
                                                                                    p_.initial_acceleration));
      const double g1 = q_(0) - ramp_height();
      if (g1 < 0.0) consider(g0, g1, 0.0, Land);
    }
    if (ev == None || events >= p_.max_events_per_step) {
      if (ev != None) {
        rep.status = StepStatus::NotConverged;
        rep.message = fmt::format("more than {} state switches in one step", p_.max_events_per_step);
      }
      t_ = t_end;
      return rep;
    }
    // Redo up to the event, then switch.
    q_ = saved_q, v_ = saved_v, a_ = saved_a, e_ = saved_e, t_ = saved_t, tab_v_ = saved_tv;
    // A part shorter than a thousandth of the step switches at its start instead: Newmark's acceleration is a
    // difference of displacements over beta h^2, whose round-off grows as 1/h^2 (a part of 1e-12 dt gave 1e13 m/s^2
    // of spurious acceleration and the next step blew up: the energy test of the contact states in test_lul).
    const double h = frac * remaining;
    if (h > 1e-3 * dt) {
      advance(f, h);
      ++rep.substeps;
    }
    remaining -= h;
    switch (ev) {
      case Down: ++contact_state_; break;
      case Up: --contact_state_; break;
      case LeaveRamp: on_ramp_ = false; e_(0) = 0.0; break;
      case Land: on_ramp_ = true; q_(0) = ramp_height(); break;
      case None: break;
    }
    if (remaining <= 1e-12 * dt) {
      t_ = t_end;
      return rep;
    }
  }
}

SliderMotion MultiStateSuspension::motion() const {
  SliderMotion m;
  const std::size_t map[3] = {idx(SliderDof::Z), idx(SliderDof::Pitch), idx(SliderDof::Roll)};
  for (int i = 0; i < 3; ++i) {
    m.displacement[map[i]] = q_(i + 1);
    m.velocity[map[i]] = v_(i);
    m.acceleration[map[i]] = a_(i);
  }
  m.displacement[idx(SliderDof::Pitch)] += p_.static_pitch;
  m.displacement[idx(SliderDof::Roll)] += p_.static_roll;
  m.tab_z = q_(0);
  m.tab_vz = tab_v_;
  return m;
}

std::vector<ContactStateParams> read_contact_states(core::TextReader& r, int n_states, double gram,
                                                    std::vector<int>* header_lines) {
  if (n_states < 2 || n_states > 5)
    throw r.error("N_Sta", fmt::format("expected 2 <= N_Sta <= 5, found {}", n_states));
  std::vector<ContactStateParams> out;
  for (int s = 2; s <= n_states; ++s) {
    const std::string tag = fmt::format("State_{}", s);
    auto tok = r.read_tokens(tag + " header");
    if (tok.empty() || tok[0].substr(0, 6) != "State_")
      throw r.error(tag + " header", fmt::format("expected a line starting with '{}'", tag));
    if (header_lines) header_lines->push_back(r.line_number());
    ContactStateParams c;
    auto f = r.read_reals({fmt::format("f{}1(gram)", s), fmt::format("f{}2(gram)", s), "n/a", "n/a"});
    c.upper_force = f[0] * gram;
    c.lower_force = f[1] * gram;
    for (int i = 0; i < 4; ++i) {
      auto row = r.read_reals(4, [&](int j) { return fmt::format("{} stiffness({},{})", tag, i + 1, j + 1); });
      for (int j = 0; j < 4; ++j) c.stiffness(i, j) = row[static_cast<std::size_t>(j)];
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace hdi::suspension
