// The Gaussian-summit integrals F_n(s) against closed forms, physics.md, an exact recurrence and asymptotics.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/contact/asperity_integrals.hpp"

using namespace hdi::contact;

TEST_CASE("F1 by quadrature equals its closed form", "[contact][integrals]") {
  // closed form phi(s) - s Q(s) is independent of the quadrature; 1e-11 leaves room for the 1e-13 tolerance
  for (double s = -8.0; s <= 12.0; s += 0.37) CHECK(asperity_integral(1.0, s) == Approx(asperity_f1(s)).epsilon(1e-11));
  // F0 = Q(s)
  for (double s = -5.0; s <= 10.0; s += 0.71) CHECK(asperity_integral(0.0, s) == Approx(normal_tail(s)).epsilon(1e-11));
}

TEST_CASE("F_n at zero separation equals the Gaussian moment formula", "[contact][integrals]") {
  // integral_0^inf x^n phi dx = 2^(n/2) Gamma((n+1)/2) / (2 sqrt(pi)) exactly
  for (double n : {0.5, 1.0, 1.5, 2.5}) {
    double exact = std::pow(2.0, n / 2) * std::tgamma((n + 1) / 2) / (2 * std::sqrt(std::numbers::pi));
    CHECK(asperity_integral(n, 0.0) == Approx(exact).epsilon(1e-12));
  }
}

TEST_CASE("F1 and F3/2 match the reference table of physics.md", "[contact][integrals]") {
  // physics.md quotes 4 significant digits; its F3/2(2) = 6.646e-3 and F3/2(4) = 4.438e-6 sit 3.3e-4 and 2.6e-4
  // below the exact values (mpmath below), so 6e-4 relative is the tolerance against that table
  const double s[] = {0, 1, 2, 3, 4};
  const double f1[] = {0.3989, 0.08332, 8.490e-3, 3.822e-4, 7.145e-6};
  const double f32[] = {0.4300, 0.07567, 6.646e-3, 2.639e-4, 4.438e-6};
  // 30-digit mpmath quadrature of the same integrals (independent of this code), given to 10 digits
  const double f1_mp[] = {0.3989422804, 0.08331547059, 0.008490702617, 0.000382154317, 7.145258432e-6};
  const double f32_mp[] = {0.4300199937, 0.07566817739, 0.006648177624, 0.0002639675543, 4.439155959e-6};
  for (int i = 0; i < 5; ++i) {
    CHECK(asperity_integral(1.0, s[i]) == Approx(f1[i]).epsilon(6e-4));
    CHECK(asperity_integral(1.5, s[i]) == Approx(f32[i]).epsilon(6e-4));
    CHECK(asperity_f32_fast(s[i]) == Approx(f32[i]).epsilon(6e-4));
    // 10 digits quoted: 1e-9 relative
    CHECK(asperity_integral(1.0, s[i]) == Approx(f1_mp[i]).epsilon(1e-9));
    CHECK(asperity_integral(1.5, s[i]) == Approx(f32_mp[i]).epsilon(1e-9));
  }
}

TEST_CASE("half-integer integrals obey the recurrence F(n+1) = n F(n-1) - s F(n)", "[contact][integrals]") {
  // integration by parts (x phi = -phi') gives the identity exactly; 1e-10 relative to the largest term
  for (double s = -9.0; s <= 15.0; s += 0.53) {
    double f12 = asperity_integral(0.5, s), f32 = asperity_integral(1.5, s), f52 = asperity_integral(2.5, s);
    double scale = std::abs(1.5 * f12) + std::abs(s * f32);
    CHECK(std::abs(f52 - (1.5 * f12 - s * f32)) <= 1e-10 * scale);
  }
}

TEST_CASE("F3/2 follows its asymptotic series at large separation", "[contact][integrals]") {
  // F_n(s) ~ phi(s) sum_k (-1/2)^k / k! Gamma(n+2k+1) / s^(n+2k+1); truncated after 12 terms, the error is below
  // the first omitted term, and the quadrature is asked for 1e-13: tolerance = that term + 1e-12 relative
  for (double s : {12.0, 20.0, 25.0, 29.5}) {
    const double n = 1.5;
    auto term = [&](int k) {
      return std::pow(-0.5, k) / std::tgamma(k + 1.0) * std::tgamma(n + 2 * k + 1) / std::pow(s, n + 2 * k + 1);
    };
    double sum = 0;
    for (int k = 0; k < 12; ++k) sum += term(k);
    double asym = normal_density(s) * sum, omitted = normal_density(s) * std::abs(term(12));
    CHECK(std::abs(asperity_integral(n, s) - asym) <= omitted + 1e-12 * asym);
  }
}

TEST_CASE("tail integrals add up to the full integral", "[contact][integrals]") {
  // T_n(s, c) + integral_s^(s+c) = F_n; for n = 1 the split is closed form: T_1 = F_1(s+c) + c Q(s+c)
  for (double s : {-3.0, 0.0, 2.5})
    for (double c : {0.1, 1.0, 4.0})
      CHECK(asperity_integral_tail(1.0, s, c) ==
            Approx(asperity_f1(s + c) + c * normal_tail(s + c)).epsilon(1e-11));
}

TEST_CASE("tabulated F3/2 stays within 1e-6 relative error of the quadrature", "[contact][integrals]") {
  // the accuracy requirement; the points avoid the table nodes (step 1/32) on purpose
  double worst = 0;
  for (double s = -12.0; s <= 29.9; s += 0.0137) {
    double exact = asperity_integral(1.5, s);
    worst = std::max(worst, std::abs(asperity_f32_fast(s) - exact) / exact);
  }
  CHECK(worst < 1e-6);
}
