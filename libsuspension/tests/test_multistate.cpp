#include <catch2/catch.hpp>
#include <cmath>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "hdi/core/units.hpp"
#include "hdi/suspension/multistate.hpp"

using namespace hdi::suspension;
using hdi::units::gram_force;

namespace {
std::string data(const std::string& name) { return std::string(HDI_SOURCE_DIR) + "/libsuspension/tests/data/" + name; }

// The manual's three states (dynamics.def of 421.40, example 2), typed from the manual independently of the reader.
std::vector<ContactStateParams> manual_states() {
  std::vector<ContactStateParams> s(3);
  s[0].upper_force = 100 * gram_force, s[0].lower_force = -2e-3 * gram_force;
  s[0].stiffness << 4.7059e+02, -6.4629e+02, -5.1956e-03, 5.3608e-03, -6.4629e+02, 9.0224e+02, 1.4907e-02,
      -7.3546e-03, -5.1956e-03, 1.4907e-02, 7.3044e-05, -4.3056e-08, 5.3608e-03, -7.3546e-03, -4.3056e-08, 7.0547e-05;
  s[1].upper_force = -2e-3 * gram_force, s[1].lower_force = -0.112 * gram_force;
  s[1].stiffness << 2.3761e+01, -2.5262e+01, -1.9919e-02, 2.4349e-04, -2.5262e+01, 3.9096e+01, 3.5343e-02,
      -2.4290e-04, -1.9919e-02, 3.5343e-02, 7.2297e-05, -2.1075e-07, 2.4349e-04, -2.4290e-04, -2.1075e-07, 7.0489e-05;
  s[2].upper_force = -0.112 * gram_force, s[2].lower_force = -100 * gram_force;
  s[2].stiffness << 3.9758e+02, -5.5334e+02, -1.1029e-01, 8.2594e-02, -5.5334e+02, 7.8509e+02, 1.6302e-01,
      -1.1503e-01, -1.1029e-01, 1.6302e-01, 9.4349e-05, -2.2901e-05, 8.2594e-02, -1.1503e-01, -2.2901e-05, 5.8148e-04;
  return s;
}
}  // namespace

TEST_CASE("Four DOF state reader parses the manual example blocks in SI", "[suspension][multistate]") {
  auto r = hdi::core::TextReader::from_file(data("states_421_40.txt"));
  const auto s = read_contact_states(r, 4);
  const auto m = manual_states();
  REQUIRE(s.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(s[i].upper_force == Approx(m[i].upper_force).epsilon(1e-15));
    CHECK(s[i].lower_force == Approx(m[i].lower_force).epsilon(1e-15));
    CHECK((s[i].stiffness - m[i].stiffness).norm() == 0.0);
  }
  auto bad = hdi::core::TextReader::from_file(data("states_bad.txt"));
  try {
    read_contact_states(bad, 3);
    FAIL("no error");
  } catch (const hdi::InputError& e) {
    CHECK(e.line() == 7);  // the short row swallows the next line's first value; the bad token is on line 7
    CHECK_THAT(e.field(), Catch::Contains("State_2 stiffness(4,"));
  }
}

TEST_CASE("Four DOF model switches state at the dimple preload and the limiter force", "[suspension][multistate]") {
  // Tab held on a fixed ramp; a suction force on the slider grows slowly (quasi-static): F_S follows it and
  // the slider deflects by the inverse of the current state's slider block (the tab row gives the ramp force).
  MultiStateParams p;
  p.states = manual_states();
  p.ramp = RampMotion::Fixed;
  p.preload = 0.0;
  p.vertical_damping = 0.02, p.pitch_damping = 2e-8, p.roll_damping = 2e-8;  // zeta 0.3..2: quasi-static
  MultiStateInitial init;
  init.tab_on_ramp = true;
  init.slider_force_given = true;  // slider free of load at start: F_S = 0
  MultiStateSuspension s(p, init);
  const double fmax = 0.3 * gram_force, T = 2.0, dt = 1e-4;
  std::vector<std::array<double, 3>> switches;  // (new state, F_S before and after the switching step)
  int state = s.state();
  REQUIRE(state == 2);
  // Expected displacement: piecewise sum of K_i^{-1} dF over the states crossed (tab fixed: slider block).
  auto expected = [&](double f) {
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    const auto st = manual_states();
    double from = 0.0;
    for (const auto& c : st) {
      const double to = std::max(f, c.lower_force);
      if (to < from) {
        q += c.stiffness.bottomRightCorner<3, 3>().inverse() * Eigen::Vector3d(to - from, 0, 0);
        from = to;
      }
    }
    return q;
  };
  double max_err = 0.0;
  for (int i = 1; i * dt <= T + 1e-12; ++i) {
    const double f = -fmax * i * dt / T;
    SliderLoads l;
    l.slider[idx(SliderDof::Z)] = f;
    const double fs_before = s.slider_force();
    s.step(l, dt);
    if (s.state() != state) switches.push_back({double(s.state()), fs_before, s.slider_force()}), state = s.state();
    const Eigen::Vector3d q = expected(f);
    const auto m = s.motion();
    max_err = std::max(max_err, std::abs(m.displacement[idx(SliderDof::Z)] - q(0)));
  }
  REQUIRE(switches.size() == 2);
  CHECK(switches[0][0] == 3);
  CHECK(switches[1][0] == 4);
  // the switching step brackets the manual's threshold: F_S before > threshold >= F_S after (no early or late
  // switch), with the crossing seen in the step it happens
  const double f_dimple = 2e-3 * gram_force, f_limiter = 0.112 * gram_force;
  CHECK(switches[0][1] > -f_dimple);
  CHECK(switches[0][2] <= -f_dimple);
  CHECK(switches[1][1] > -f_limiter);
  CHECK(switches[1][2] <= -f_limiter);
  // damping lag (c/k_eff) / T: state 3 (k_eff 21.9 N/m) 0.02/21.9/2 = 5e-4 of the final deflection; allow 1 %
  CHECK(max_err < 1e-2 * std::abs(expected(-fmax)(0)));
  // F_S equals the applied load in quasi-static equilibrium, and the ramp force follows the tab row
  CHECK(s.slider_force() == Approx(-fmax).epsilon(2e-3));
}

TEST_CASE("Four DOF static deflection in each state matches the inverse of its matrix", "[suspension][multistate]") {
  const auto st = manual_states();
  for (std::size_t k = 0; k < st.size(); ++k) {
    MultiStateParams p;
    p.states = st;
    p.ramp = RampMotion::Fixed;
    p.vertical_damping = 0.2, p.pitch_damping = 4e-8, p.roll_damping = 4e-8;
    MultiStateInitial init;
    init.tab_on_ramp = true;
    init.slider_force_given = true;
    // start in the middle of state k (F_S inside (f_k2, f_k1]) at rest
    const double mid = k == 0 ? 0.05 * gram_force : k == 1 ? -0.05 * gram_force : -0.2 * gram_force;
    init.slider_force = {mid, 0.0, 0.0};
    init.loads = {mid, 0.0, 0.0};  // at rest in equilibrium at t = 0
    MultiStateSuspension s(p, init);
    REQUIRE(s.state() == static_cast<int>(k) + 2);
    // loads: a small force and moments (kept inside the state), balanced by the initial F_S
    const Eigen::Vector3d df(-0.01 * gram_force, 2e-9, -1.5e-9);
    SliderLoads l;
    l.slider[idx(SliderDof::Z)] = mid + df(0);
    l.slider[idx(SliderDof::Pitch)] = df(1);
    l.slider[idx(SliderDof::Roll)] = df(2);
    for (int i = 0; i < 20000; ++i) s.step(l, 1e-5);
    REQUIRE(s.state() == static_cast<int>(k) + 2);
    const Eigen::Vector3d q = st[k].stiffness.bottomRightCorner<3, 3>().inverse() * df;  // tab held
    const auto m = s.motion();
    // settled after 0.2 s of near-critical damping: residual transient < 1e-6 relative
    CHECK(m.displacement[idx(SliderDof::Z)] == Approx(q(0)).epsilon(1e-4));
    CHECK(m.displacement[idx(SliderDof::Pitch)] == Approx(q(1)).epsilon(1e-4));
    CHECK(m.displacement[idx(SliderDof::Roll)] == Approx(q(2)).epsilon(1e-4));
    // ramp force change from the tab row of the same matrix
    const double dfl = st[k].stiffness.block<1, 3>(0, 1).dot(q);
    CHECK(s.ramp_force() == Approx(dfl).epsilon(1e-4));
  }
}

TEST_CASE("Ramp travel follows the initial acceleration and the steady speed", "[suspension][multistate]") {
  const double v = 0.1, a0 = 1e4, t1 = v / a0;  // full speed after 10 us
  CHECK(ramp_travel(0.5 * t1, v, a0) == Approx(0.5 * a0 * 0.25 * t1 * t1).epsilon(1e-14));
  CHECK(ramp_speed(2 * t1, v, a0) == v);
  // beyond t1 the travel is the uniform motion less the distance lost while accelerating, v^2/(2 a0)
  CHECK(ramp_travel(1e-3, v, a0) == Approx(v * 1e-3 - v * v / (2 * a0)).epsilon(1e-14));
  CHECK(ramp_travel(1e-3, v, 0.0) == Approx(v * 1e-3).epsilon(1e-15));  // "zero": full speed at once
}

TEST_CASE("Four DOF tab lifts off the ramp during load when the air bearing takes the slider", "[suspension][multistate]") {
  // Load: the ramp moves down at 0.1 m/s; the slider hangs at F_S = 0 with the ramp force f0 on the tab. A
  // stiff spring stands in for the air bearing below the slider. When it carries the load the ramp force
  // drops to zero and the tab leaves the ramp: the model enters the free state.
  MultiStateParams p;
  p.states = manual_states();
  p.ramp = RampMotion::Load;
  p.speed = 0.1;
  p.preload = 2.5 * gram_force;
  p.vertical_damping = 0.05;
  MultiStateInitial init;
  init.tab_on_ramp = true;
  init.ramp_force = p.preload;
  init.slider_force_given = true;
  MultiStateSuspension s(p, init);
  const double k_ab = 2e5, z_disk = -20e-6;  // "air bearing" spring acting below z = -20 um
  bool freed = false;
  double t_free = 0;
  for (int i = 0; i < 20000 && !freed; ++i) {
    const double z = s.motion().displacement[idx(SliderDof::Z)];
    SliderLoads l;
    l.slider[idx(SliderDof::Z)] = z < z_disk ? k_ab * (z_disk - z) : 0.0;
    s.step(l, 1e-7);
    if (s.state() == 1) freed = true, t_free = s.time();
  }
  REQUIRE(freed);
  CHECK(s.ramp_force() == 0.0);
  CHECK(t_free > 0.0);
}
