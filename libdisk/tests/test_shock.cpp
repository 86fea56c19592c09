// Shock pulses: amplitude, duration and impulse against closed forms.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "hdi/disk/shock.hpp"
#include "test_util.hpp"

using namespace hdi::disk;
using std::numbers::pi;
const double g = hdi::units::standard_gravity;

namespace {
// Composite Simpson rule of the acceleration on [a, b] with n (even) intervals.
double simpson(const Shock& s, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = s.acceleration(a) + s.acceleration(b);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * s.acceleration(a + i * h);
  return sum * h / 3;
}
ShockParams pulse(ShockMode m, double t0, double T, double M_g, double tau = 0) {
  ShockParams p;
  p.mode = m, p.start_time = t0, p.pulse_width = T, p.magnitude = M_g * g, p.time_constant = tau;
  return p;
}
}  // namespace

TEST_CASE("Half sine shock has its amplitude duration and impulse", "[disk][shock]") {
  const double t0 = 0.1e-3, T = 0.5e-3, M = 300;
  Shock s(pulse(ShockMode::HalfSine, t0, T, M));
  CHECK(s.acceleration_g(t0 + T / 2) == Approx(M).epsilon(1e-14));
  CHECK(s.acceleration_g(t0 + T / 6) == Approx(M / 2).epsilon(1e-12));  // sin(pi / 6)
  CHECK(s.acceleration(t0 - 1e-9) == 0.0);
  CHECK(s.acceleration(t0 + T + 1e-9) == 0.0);
  // impulse 2 M T / pi; Simpson with 2000 intervals on a smooth half period: error ~1e-13 relative
  CHECK(simpson(s, t0, t0 + T, 2000) == Approx(2 * M * g * T / pi).epsilon(1e-10));
  CHECK(s.velocity_change(1.0) == Approx(2 * M * g * T / pi).epsilon(1e-14));
  CHECK(s.velocity_change(t0 + T / 2) == Approx(M * g * T / pi).epsilon(1e-14));
}

TEST_CASE("Square shock is constant over its width", "[disk][shock]") {
  const double t0 = 0.2e-3, T = 0.3e-3, M = 100;
  Shock s(pulse(ShockMode::Square, t0, T, M));
  CHECK(s.acceleration_g(t0) == Approx(M));
  CHECK(s.acceleration_g(t0 + 0.999 * T) == Approx(M));
  CHECK(s.acceleration(t0 + T) == 0.0);
  CHECK(s.acceleration(t0 - 1e-9) == 0.0);
  CHECK(s.velocity_change(1.0) == Approx(M * g * T).epsilon(1e-14));
}

TEST_CASE("Constant sinusoid shock alternates with half period equal to the pulse width", "[disk][shock]") {
  const double t0 = 0.0, T = 0.25e-3, M = 50;
  Shock s(pulse(ShockMode::Sinusoid, t0, T, M));
  CHECK(s.acceleration_g(T / 2) == Approx(M).epsilon(1e-14));
  CHECK(s.acceleration_g(1.5 * T) == Approx(-M).epsilon(1e-12));
  CHECK(s.acceleration_g(10.5 * T) == Approx(M).epsilon(1e-10));
  // a whole period integrates to zero (Simpson on 4000 intervals: ~1e-14 of M T)
  CHECK(simpson(s, 0, 2 * T, 4000) == Approx(0.0).margin(1e-12 * M * g * T));
}

TEST_CASE("Decaying sinusoid shock decays with its time constant", "[disk][shock]") {
  const double t0 = 1e-4, T = 0.2e-3, M = 80, tau = 0.3e-3;
  Shock s(pulse(ShockMode::DecayingSinusoid, t0, T, M, tau));
  CHECK(s.acceleration_g(t0 + T / 2) == Approx(M * std::exp(-T / 2 / tau)).epsilon(1e-13));
  CHECK(s.acceleration_g(t0 + 2.5 * T) == Approx(M * std::exp(-2.5 * T / tau)).epsilon(1e-12));
  // total impulse M w / (w^2 + 1/tau^2), w = pi / T; the tail beyond 40 tau is below e^-40
  const double w = pi / T, k = 1 / tau;
  const double total = M * g * w / (w * w + k * k);
  CHECK(simpson(s, t0, t0 + 40 * tau, 200000) == Approx(total).epsilon(1e-9));
  CHECK(s.velocity_change(t0 + 60 * tau) == Approx(total).epsilon(1e-12));
}

TEST_CASE("Tabulated shock interpolates its points and is zero outside them", "[disk][shock]") {
  ShockParams p;
  p.mode = ShockMode::Table;
  p.table_times = {1e-4, 2e-4, 4e-4};
  p.table_accelerations = {0.0, 200 * g, 0.0};
  Shock s(p);
  CHECK(s.acceleration_g(1.5e-4) == Approx(100));
  CHECK(s.acceleration_g(3.5e-4) == Approx(50));
  CHECK(s.acceleration(0.5e-4) == 0.0);
  CHECK(s.acceleration(5e-4) == 0.0);
  CHECK(s.velocity_change(1.0) == Approx(0.5 * 200 * g * 3e-4).epsilon(1e-14));  // triangle area
  CHECK(s.velocity_change(2e-4) == Approx(0.5 * 200 * g * 1e-4).epsilon(1e-14));
}

TEST_CASE("Shock parameters refuse a missing pulse width or time constant", "[disk][shock][validate]") {
  CHECK_THROWS_WITH(Shock(pulse(ShockMode::HalfSine, 0, 0, 10)), Catch::Contains("pulse_width"));
  CHECK_THROWS_WITH(Shock(pulse(ShockMode::DecayingSinusoid, 0, 1e-4, 10, -1)), Catch::Contains("time_constant"));
  CHECK_THROWS_AS(shock_mode_from_code(6, "shmod"), hdi::ConfigError);
  ShockParams t;
  t.mode = ShockMode::Table;
  t.table_times = {0.0};
  t.table_accelerations = {1.0};
  CHECK_THROWS_WITH(Shock(t), Catch::Contains("at least 2"));
}

TEST_CASE("Shock table file is read in G and converted to SI", "[disk][shock][files]") {
  auto p = read_shock_table(hdi::test::disk_data("shock_table.dat"));
  REQUIRE(p.table_times.size() == 3);
  CHECK(p.table_times[1] == 2e-4);
  CHECK(p.table_accelerations[1] == Approx(150 * g));
  try {
    read_shock_table(hdi::test::disk_data("shock_short.dat"));
    FAIL("no InputError");
  } catch (const hdi::InputError& e) {
    CHECK_THAT(e.file(), Catch::Contains("shock_short.dat"));
    CHECK(e.field() == "shock table");
  }
}
