// FE spinning disk against independent solutions: the Bessel-function characteristic equation of the clamped-free
// annular plate, a 1-D radial Ritz solve of the spinning plate (Legendre basis, its own quadrature), the
// rotating-disk stresses' equilibrium, the axisymmetric plate under uniform load, and the frame change that
// splits forward and backward waves.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <numbers>
#include <vector>

#include "hdi/core/error.hpp"
#include "hdi/disk/fe_disk.hpp"

using namespace hdi::disk;
using std::numbers::pi;

namespace {
// The CML Air sample disk of DynLULS.def (95 mm class aluminium substrate, 3.5" hub).
FeDiskParams cml_disk(int nr, int nt, double omega = 0) {
  FeDiskParams p;
  p.inner_radius = 10.01e-3, p.outer_radius = 32.5e-3, p.thickness = 0.635e-3;
  p.youngs_modulus = 7.5e10, p.poisson_ratio = 0.3, p.density = 2710;
  p.radial_elements = nr, p.angular_elements = nt, p.angular_speed = omega;
  return p;
}
double rigidity(const FeDiskParams& p) {
  return p.youngs_modulus * std::pow(p.thickness, 3) / (12 * (1 - p.poisson_ratio * p.poisson_ratio));
}

// ---- Bessel-function characteristic equation (Leissa, Vibration of Plates, NASA SP-160, 1969, section 2.2) ----
// W = A J_n(kr) + B Y_n(kr) + C I_n(kr) + D K_n(kr); clamped at a (W = W' = 0), free at b (M_r = V_r = 0).
double characteristic(int n, double k, const FeDiskParams& p) {
  const double a = p.inner_radius, b = p.outer_radius, nu = p.poisson_ratio, nn = n * n;
  Eigen::Matrix4d m;
  for (int c = 0; c < 4; ++c) {
    auto z = [&](double x, int order) {
      switch (c) {
        case 0: return std::cyl_bessel_j(order, x);
        case 1: return std::cyl_neumann(order, x);
        case 2: return std::cyl_bessel_i(order, x);
        default: return std::cyl_bessel_k(order, x);
      }
    };
    const bool modified = c >= 2;
    auto zd = [&](double x) {  // dZ_n/dx by the recurrences Z' = -Z_{n+1} + n Z / x (J, Y, K), I_{n+1} + n I / x
      const double up = z(x, n + 1);
      return (c == 2 ? up : -up) + n * z(x, n) / x;
    };
    auto zdd = [&](double x) {  // from Bessel's (modified) equation
      const double zv = z(x, n), d1 = zd(x);
      return modified ? -d1 / x + (1 + nn / (x * x)) * zv : -d1 / x - (1 - nn / (x * x)) * zv;
    };
    const double xa = k * a, xb = k * b;
    m(0, c) = z(xa, n);
    m(1, c) = k * zd(xa);
    const double w = z(xb, n), w1 = k * zd(xb), w2 = k * k * zdd(xb);
    m(2, c) = w2 + nu * (w1 / b - nn * w / (b * b));
    // V_r: d/dr(lap W) - (1 - nu) n^2 / r^2 (W' - W / r); lap Z(kr) cos = -/+ k^2 Z
    m(3, c) = (modified ? 1 : -1) * k * k * w1 - (1 - nu) * nn / (b * b) * (w1 - w / b);
  }
  // scale columns to unit norm so that the sign test is not swamped by the growth of I_n
  for (int c = 0; c < 4; ++c) m.col(c) /= m.col(c).norm();
  return m.determinant();
}
// Lowest root k of the characteristic equation; frequency [Hz] = k^2 sqrt(D / rho h) / 2 pi.
double bessel_frequency(int n, const FeDiskParams& p) {
  const double b = p.outer_radius;
  double k0 = 0.2 / b, f0 = characteristic(n, k0, p);
  for (double k1 = k0 + 0.005 / b;; k1 += 0.005 / b) {
    const double f1 = characteristic(n, k1, p);
    if (f0 * f1 <= 0) {
      double lo = k0, hi = k1, flo = f0;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi), fm = characteristic(n, mid, p);
        if (flo * fm <= 0) hi = mid;
        else lo = mid, flo = fm;
      }
      const double k = 0.5 * (lo + hi);
      return k * k * std::sqrt(rigidity(p) / (p.density * p.thickness)) / (2 * pi);
    }
    k0 = k1, f0 = f1;
    if (k1 * b > 60) return -1;
  }
}

// ---- 1-D radial Ritz solve of the spinning plate, W(r) = sum c_k s^2 P_k(2 s - 1), s = (r - a) / (b - a) ----
struct Ritz {
  double frequency = 0;        // [Hz], rotating frame, lowest mode of n nodal diameters
  Eigen::VectorXd coef;        // W coefficients, scaled to W(b) = 1
  double a = 0, len = 0;
  // W and dW/dr at r
  std::pair<double, double> eval(double r) const {
    const double s = (r - a) / len, x = 2 * s - 1;
    double p0 = 1, p1 = x, d0 = 0, d1 = 1, w = 0, wd = 0;
    for (int k = 0; k < coef.size(); ++k) {
      double pk, dk;
      if (k == 0) pk = 1, dk = 0;
      else if (k == 1) pk = x, dk = 1;
      else {
        pk = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        dk = d0 + (2 * k - 1) * p1;
        p0 = p1, p1 = pk, d0 = d1, d1 = dk;
      }
      w += coef[k] * s * s * pk;
      wd += coef[k] * (2 * s * pk + s * s * 2 * dk) / len;
    }
    return {w, wd};
  }
};
Ritz ritz(int n, double omega, const FeDiskParams& p, int nb = 14) {
  const double a = p.inner_radius, b = p.outer_radius, len = b - a, nu = p.poisson_ratio, h = p.thickness,
               rho = p.density, dd = rigidity(p), nn = n * n;
  // Timoshenko & Goodier section 32: sigma_r = A - B/r^2 - (3+nu) rho w^2 r^2 / 8, sigma_t = A + B/r^2 - (1+3nu)...
  const double w2 = omega * omega;
  const double bb = ((1 - nu * nu) * rho * w2 * a * a / 8 - (1 - nu) * (3 + nu) * rho * w2 * b * b / 8) /
                    ((1 - nu) / (b * b) + (1 + nu) / (a * a));
  const double aa = (3 + nu) * rho * w2 * b * b / 8 + bb / (b * b);
  // Gauss-Legendre on [a, b], 64 points (Golub-Welsch through Eigen's symmetric eigen solver)
  const int nq = 64;
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(nq, nq);
  for (int i = 1; i < nq; ++i) jac(i, i - 1) = jac(i - 1, i) = i / std::sqrt(4.0 * i * i - 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gw(jac);
  Eigen::MatrixXd km = Eigen::MatrixXd::Zero(nb, nb), mm = Eigen::MatrixXd::Zero(nb, nb);
  for (int q = 0; q < nq; ++q) {
    const double z = gw.eigenvalues()[q], wq = 2 * std::pow(gw.eigenvectors()(0, q), 2) * len / 2;
    const double s = (z + 1) / 2, r = a + s * len;
    Eigen::VectorXd f(nb), f1(nb), f2(nb);
    double p0 = 0, p1 = 0, d0 = 0, d1 = 0, e0 = 0, e1 = 0;
    for (int k = 0; k < nb; ++k) {
      double pk, dk, ek;  // P_k(z), P_k', P_k''
      if (k == 0) pk = 1, dk = 0, ek = 0;
      else if (k == 1) pk = z, dk = 1, ek = 0;
      else {
        pk = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        dk = d0 + (2 * k - 1) * p1;
        ek = e0 + (2 * k - 1) * d1;
      }
      p0 = p1, p1 = pk, d0 = d1, d1 = dk, e0 = e1, e1 = ek;
      // phi = s^2 P(z), z = 2 s - 1, ds/dr = 1 / len
      f[k] = s * s * pk;
      f1[k] = (2 * s * pk + 2 * s * s * dk) / len;
      f2[k] = (2 * pk + 8 * s * dk + 4 * s * s * ek) / (len * len);
    }
    const Eigen::VectorXd k1 = f2, k2 = f1 / r - nn * f / (r * r), tw = n * (f1 / r - f / (r * r));
    const double sr = aa - bb / (r * r) - (3 + nu) * rho * w2 * r * r / 8;
    const double st = aa + bb / (r * r) - (1 + 3 * nu) * rho * w2 * r * r / 8;
    km += wq * r *
          (dd * (k1 * k1.transpose() + k2 * k2.transpose() + nu * (k1 * k2.transpose() + k2 * k1.transpose()) +
                 2 * (1 - nu) * tw * tw.transpose()) +
           h * (sr * f1 * f1.transpose() + st * nn / (r * r) * f * f.transpose()));
    mm += wq * r * rho * h * f * f.transpose();
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(km, mm);
  Ritz res;
  res.frequency = std::sqrt(ges.eigenvalues()[0]) / (2 * pi);
  res.coef = ges.eigenvectors().col(0);
  res.a = a, res.len = len;
  res.coef /= res.eval(b).first;
  return res;
}

// Critical speed of the Ritz model: f(W) = n W / 2 pi, by bisection.
double ritz_critical_speed(int n, const FeDiskParams& p) {
  double lo = 0, hi = 2 * pi * ritz(n, 0, p).frequency;  // f(W) >= f(0) > n W / 2 pi for W < 2 pi f(0) / n
  while (ritz(n, hi, p).frequency * 2 * pi > n * hi) hi *= 2;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ritz(n, mid, p).frequency * 2 * pi > n * mid ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

const DiskMode& pick(const DiskModalResult& r, int n) {
  for (const DiskMode& m : r.modes)
    if (m.nodal_diameters == n && m.nodal_circles == 0) return m;
  FAIL("no (" << n << ", 0) mode among the computed ones");
  return r.modes.front();
}
}  // namespace

TEST_CASE("The radial Ritz oracle reproduces the Bessel characteristic-equation frequencies",
          "[disk][fedisk]") {
  const FeDiskParams p = cml_disk(1, 8);
  for (int n = 0; n <= 5; ++n) {
    const double fb = bessel_frequency(n, p), fr = ritz(n, 0, p).frequency;
    INFO("n = " << n << ": Bessel " << fb << " Hz, Ritz " << fr << " Hz");
    // two independent exact methods: agreement to the Ritz basis truncation (14 Legendre terms, ~1e-9)
    CHECK(fr == Approx(fb).epsilon(1e-7));
  }
}

TEST_CASE("The clamped-free annular plate at rest has the Bessel frequencies for 0 to 5 nodal diameters",
          "[disk][fedisk]") {
  const FeDiskParams p = cml_disk(6, 30);
  const FeDisk disk(p);
  const DiskModalResult res = disk.modes(24, 0.0);
  REQUIRE(res.converged);
  for (int n = 0; n <= 5; ++n) {
    const double fe = pick(res, n).frequency, ref = bessel_frequency(n, p);
    INFO("n = " << n << ": FE " << fe << " Hz, Bessel " << ref << " Hz, error " << (fe / ref - 1));
    // conforming elements: from above; 6 x 30 bicubic elements resolve n = 5 (6 elements per wave) to < 0.1 %
    CHECK(fe >= ref * (1 - 1e-9));
    CHECK(fe == Approx(ref).epsilon(1e-3));
  }
}

TEST_CASE("The FE frequencies converge at fourth order in the element size", "[disk][fedisk]") {
  // n = 3 against the Bessel root on meshes h, h/2, h/4 (both directions halved)
  std::vector<double> err;
  for (int m : {2, 4, 8}) {
    const FeDiskParams p = cml_disk(2 * m, 12 * m);
    const double ref = bessel_frequency(3, p);
    err.push_back(FeDisk(p).fundamental_mode(3, 0.0).frequency / ref - 1);
  }
  const double order1 = std::log2(err[0] / err[1]), order2 = std::log2(err[1] / err[2]);
  INFO("errors " << err[0] << " " << err[1] << " " << err[2] << ", orders " << order1 << " " << order2);
  // bicubic Hermite, conforming: eigenvalue error O(h^{2(p-1)}) = O(h^4), approached from below on these
  // meshes (observed 2.8, 3.3, 3.7 from 2 x 12 on: 4 angular elements per wave of n = 3 is pre-asymptotic)
  CHECK(order1 > 3.0);
  CHECK(order2 > order1);
  CHECK(order2 == Approx(4.0).margin(0.4));
  CHECK(err[2] > 0);  // from above
}

TEST_CASE("The spinning-disk stresses satisfy radial equilibrium and the clamp and free-edge conditions",
          "[disk][fedisk]") {
  const FeDiskParams p = cml_disk(2, 8);
  const FeDisk disk(p);
  const double w = 2 * pi * 120.0, a = p.inner_radius, b = p.outer_radius, nu = p.poisson_ratio;
  const double scale = p.density * w * w * b * b;  // stress scale [Pa]
  CHECK(std::abs(disk.membrane_stress(b, w).radial) < 1e-13 * scale);
  // u_r = r (sigma_t - nu sigma_r) / E = 0 at the clamp
  const MembraneStress s0 = disk.membrane_stress(a, w);
  CHECK(std::abs(s0.circumferential - nu * s0.radial) < 1e-13 * scale);
  // d(r sigma_r)/dr - sigma_t + rho w^2 r^2 = 0, central differences (error ~ h^2 ~ 1e-9 relative)
  for (double r : {0.012, 0.02, 0.03}) {
    const double hh = 1e-6;
    const double drs = ((r + hh) * disk.membrane_stress(r + hh, w).radial -
                        (r - hh) * disk.membrane_stress(r - hh, w).radial) /
                       (2 * hh);
    const double res = drs - disk.membrane_stress(r, w).circumferential + p.density * w * w * r * r;
    CHECK(std::abs(res) < 1e-7 * scale);
  }
  // compatibility: u = r (sigma_t - nu sigma_r) / E gives sigma_r = E/(1-nu^2) (du/dr + nu u / r)
  for (double r : {0.015, 0.025}) {
    const double hh = 1e-6;
    auto u = [&](double x) {
      const MembraneStress s = disk.membrane_stress(x, w);
      return x * (s.circumferential - nu * s.radial) / p.youngs_modulus;
    };
    const double du = (u(r + hh) - u(r - hh)) / (2 * hh);
    const double sr = p.youngs_modulus / (1 - nu * nu) * (du + nu * u(r) / r);
    CHECK(sr == Approx(disk.membrane_stress(r, w).radial).epsilon(1e-6));
  }
}

TEST_CASE("Membrane stiffening raises the rotating-frame frequencies as the radial Ritz solution does",
          "[disk][fedisk]") {
  const double omega = 2 * pi * 250.0;  // 15000 rpm
  const FeDiskParams p = cml_disk(6, 30, omega);
  const FeDisk disk(p);
  const DiskModalResult res = disk.modes(24, omega);
  const DiskModalResult rest = disk.modes(24, 0.0);
  for (int n = 0; n <= 5; ++n) {
    const double fe = pick(res, n).frequency, ref = ritz(n, omega, p).frequency;
    INFO("n = " << n << ": FE " << fe << " Hz, Ritz " << ref << " Hz, at rest " << pick(rest, n).frequency);
    CHECK(fe == Approx(ref).epsilon(1e-3));  // same mesh as the at-rest test: discretization < 0.1 %
    CHECK(fe > pick(rest, n).frequency);
  }
}

TEST_CASE("The critical speed is where the backward wave of the Ritz solution stands still", "[disk][fedisk]") {
  const FeDisk disk(cml_disk(6, 30));
  for (int n = 2; n <= 4; ++n) {
    const double fe = disk.critical_speed(n), ref = ritz_critical_speed(n, disk.params());
    INFO("n = " << n << ": FE " << fe * 60 / (2 * pi) << " rpm, Ritz " << ref * 60 / (2 * pi) << " rpm");
    CHECK(fe == Approx(ref).epsilon(2e-3));  // 4 x 24 mesh: frequency error < 0.1 %, doubled by the slope ratio
    const DiskMode m = disk.fundamental_mode(n, fe);
    CHECK(std::abs(m.backward_frequency) < 1e-6 * m.frequency);
  }
}

TEST_CASE("A travelling wave seen from a stationary point has the frequency f +- n Omega / 2 pi",
          "[disk][fedisk]") {
  const int n = 3;
  const FeDiskParams p0 = cml_disk(4, 24);
  const double omega = 0.6 * ritz_critical_speed(n, p0);
  FeDiskParams p = p0;
  p.angular_speed = omega;
  FeDisk disk(p);
  const Ritz rz = ritz(n, omega, p);
  const double wr = 2 * pi * rz.frequency;
  for (int dir : {+1, -1}) {
    // rotating-frame wave cos(n theta - dir w t): forward (dir = +1) or backward relative to the disk
    const Eigen::VectorXd u0 = disk.interpolate([&](double r, double t) {
      const auto [w, wd] = rz.eval(r);
      return std::array<double, 4>{w * std::cos(n * t), wd * std::cos(n * t), -n * w * std::sin(n * t),
                                   -n * wd * std::sin(n * t)};
    });
    const Eigen::VectorXd v0 = disk.interpolate([&](double r, double t) {
      const auto [w, wd] = rz.eval(r);
      return std::array<double, 4>{dir * wr * w * std::sin(n * t), dir * wr * wd * std::sin(n * t),
                                   dir * wr * n * w * std::cos(n * t), dir * wr * n * wd * std::cos(n * t)};
    });
    disk.set_state(0, u0, v0, {}, 0);
    // the n-th Fourier coefficient of w around the stationary circle r = b: c(t) ~ exp(-i f_s 2 pi t)
    const double expected = rz.frequency * dir + n * omega / (2 * pi);  // signed, stationary frame
    const double period = 1 / std::abs(rz.frequency), dt = period / 200;
    const int steps = 1000;
    double phase = 0, prev = 0, sxy = 0, sxx = 0, st = 0, sp = 0;
    auto coefficient_phase = [&]() {
      std::complex<double> c = 0;
      for (int m = 0; m < 48; ++m) {
        const double ts = 2 * pi * m / 48;
        c += disk.sample_stationary(p.outer_radius, ts).w * std::polar(1.0, -n * ts);
      }
      return std::arg(c);
    };
    prev = coefficient_phase();
    std::vector<double> ts, ph;
    ts.push_back(0), ph.push_back(0);
    for (int k = 1; k <= steps; ++k) {
      REQUIRE(disk.step(dt, {}, 0).ok);
      const double a = coefficient_phase();
      double d = a - prev;
      while (d > pi) d -= 2 * pi;
      while (d < -pi) d += 2 * pi;
      phase += d, prev = a;
      ts.push_back(k * dt), ph.push_back(phase);
    }
    for (std::size_t i = 0; i < ts.size(); ++i) st += ts[i], sp += ph[i];
    st /= static_cast<double>(ts.size()), sp /= static_cast<double>(ts.size());
    for (std::size_t i = 0; i < ts.size(); ++i) sxy += (ts[i] - st) * (ph[i] - sp), sxx += (ts[i] - st) * (ts[i] - st);
    const double measured = -sxy / sxx / (2 * pi);  // phase = -2 pi f_s t
    INFO("dir " << dir << ": stationary frequency " << measured << " Hz, expected " << expected << " Hz (f = "
                << rz.frequency << " Hz, n Omega / 2 pi = " << n * omega / (2 * pi) << " Hz)");
    // FE mesh 4 x 24 (< 0.1 %) plus Newmark period error (w dt)^2 / 12 = 8e-5 of f
    CHECK(measured == Approx(expected).epsilon(0.0).margin(2e-3 * rz.frequency));
  }
}

TEST_CASE("A uniform base acceleration deflects the disk as the axisymmetric plate solution", "[disk][fedisk]") {
  const FeDiskParams p = cml_disk(12, 12);
  const FeDisk disk(p);
  const double acc = 100 * 9.80665, q = -p.density * p.thickness * acc;  // load per area in relative coordinates
  const Eigen::VectorXd u = disk.static_response({}, acc);
  // w = c1 + c2 r^2 + c3 ln r + c4 r^2 ln r + q r^4 / (64 D): w(a) = w'(a) = 0, M_r(b) = 0, Q_r(b) = 0
  const double a = p.inner_radius, b = p.outer_radius, nu = p.poisson_ratio, dd = rigidity(p);
  Eigen::Matrix4d m;
  Eigen::Vector4d rhs;
  auto row_w = [&](double r) { return Eigen::RowVector4d(1, r * r, std::log(r), r * r * std::log(r)); };
  auto row_wd = [&](double r) { return Eigen::RowVector4d(0, 2 * r, 1 / r, 2 * r * std::log(r) + r); };
  auto row_wdd = [&](double r) { return Eigen::RowVector4d(0, 2, -1 / (r * r), 2 * std::log(r) + 3); };
  m.row(0) = row_w(a), rhs[0] = -q * std::pow(a, 4) / (64 * dd);
  m.row(1) = row_wd(a), rhs[1] = -q * std::pow(a, 3) / (16 * dd);
  m.row(2) = row_wdd(b) + nu / b * row_wd(b), rhs[2] = -q * (12 + 4 * nu) * b * b / (64 * dd);
  // Q_r = -D d/dr lap w; lap w = 4 c2 + 4 c4 (ln r + 1) + q r^2 / (4 D) -> d/dr: 4 c4 / r + q r / (2 D)
  m.row(3) = Eigen::RowVector4d(0, 0, 0, 4 / b), rhs[3] = -q * b / (2 * dd);
  const Eigen::Vector4d c = m.lu().solve(rhs);
  for (double r : {0.015, 0.025, b}) {
    const double ref = row_w(r).dot(c) + q * std::pow(r, 4) / (64 * dd);
    const double ref_d = row_wd(r).dot(c) + q * std::pow(r, 3) / (16 * dd);
    for (double th : {0.0, 1.0, 4.0}) {
      const DiskPointMotion s = disk.sample(u, nullptr, r, th);
      INFO("r = " << r << ": FE " << s.w << " m, plate " << ref << " m");
      // the exact solution lies in r^4, r^2 ln r: 6 cubic elements are within 1e-4 of it
      CHECK(s.w == Approx(ref).epsilon(1e-4));
      CHECK(s.slope_r == Approx(ref_d).epsilon(1e-3));
      CHECK(std::abs(s.slope_t) < 1e-9 * std::abs(ref_d));  // axisymmetric
    }
  }
}

TEST_CASE("Undamped average-acceleration Newmark keeps the disk energy and Rayleigh damping decays at its ratio",
          "[disk][fedisk]") {
  FeDiskParams p = cml_disk(3, 12);
  FeDisk disk(p);
  const DiskModalResult res = disk.modes(6, 0.0);
  const Eigen::VectorXd mode = res.shapes.col(0);
  const double w = 2 * pi * res.modes[0].frequency, dt = 1 / res.modes[0].frequency / 50;
  Eigen::VectorXd start = 1e-6 * mode / disk.sample(mode, nullptr, p.outer_radius, 0).w;
  disk.set_state(0, start, Eigen::VectorXd::Zero(disk.dof_count()), {}, 0);
  const double e0 = disk.energy();
  for (int k = 0; k < 300; ++k) REQUIRE(disk.step(dt, {}, 0).ok);
  CHECK(disk.energy() == Approx(e0).epsilon(1e-10));  // gamma 1/2, beta 1/4: exact for a linear system

  // damping ratio zeta = alpha / (2 w) + beta w / 2 with w in rad/s: 2 % from the alpha term, 1 % from beta
  p.rayleigh_alpha = 2 * 0.02 * w, p.rayleigh_beta = 2 * 0.01 / w;
  FeDisk damped(p);
  damped.set_state(0, start, Eigen::VectorXd::Zero(disk.dof_count()), {}, 0);
  const double z = 0.03;
  // the free decay of a single mode: energy ~ exp(-2 zeta w t), sampled at whole periods
  const int per = 50, periods = 4;
  for (int k = 0; k < per * periods; ++k) REQUIRE(damped.step(dt, {}, 0).ok);
  const double t = periods / res.modes[0].frequency;
  const double ratio = damped.energy() / e0, expected = std::exp(-2 * z * w * t);
  // Newmark's damping error is O((w dt)^2) = 1.6 % of zeta at 50 steps per period; energy at a period end ~ 1e-3
  CHECK(ratio == Approx(expected).epsilon(0.01));
}

TEST_CASE("Invalid disk parameters are refused naming the field", "[disk][fedisk]") {
  FeDiskParams p = cml_disk(4, 12);
  p.outer_radius = p.inner_radius / 2;
  p.angular_elements = 2;
  p.newmark_beta = 0.1;
  const auto problems = p.validate();
  REQUIRE(problems.size() == 3);
  CHECK(problems[0].find("outer_radius") != std::string::npos);
  CHECK(problems[1].find("angular_elements") != std::string::npos);
  CHECK(problems[2].find("newmark_beta") != std::string::npos);
  CHECK_THROWS_AS(FeDisk(p), hdi::ConfigError);
}

namespace {
// Relative displacement of q'' + 2 zeta w q' + w^2 q = -A sin(pi t / T) on [0, T], free afterwards, from rest
// (particular solution plus the damped homogeneous one fitted to q(0) = q'(0) = 0).
double half_sine_response(double w, double zeta, double A, double T, double t) {
  const double om = pi / T, wd = w * std::sqrt(1 - zeta * zeta), s = zeta * w;
  const double det = (w * w - om * om) * (w * w - om * om) + 4 * s * s * om * om;
  const double P = -A * (w * w - om * om) / det, Q = A * 2 * s * om / det;
  const double c1 = -Q, c2 = (s * c1 - om * P) / wd;
  auto forced = [&](double tt, double& x, double& v) {
    const double e = std::exp(-s * tt), c = std::cos(wd * tt), sn = std::sin(wd * tt);
    x = e * (c1 * c + c2 * sn) + P * std::sin(om * tt) + Q * std::cos(om * tt);
    v = e * ((-s * c1 + wd * c2) * c + (-s * c2 - wd * c1) * sn) + om * P * std::cos(om * tt) -
        om * Q * std::sin(om * tt);
  };
  double x, v;
  if (t <= T) {
    forced(t, x, v);
    return x;
  }
  forced(T, x, v);
  const double u = t - T;
  return std::exp(-s * u) * (x * std::cos(wd * u) + (v + s * x) / wd * std::sin(wd * u));
}
}  // namespace

TEST_CASE("The disk rim under a half-sine base pulse follows the modal closed form", "[disk][fedisk][shock]") {
  // all modes of a coarse mesh (2 x 6: 48 DOFs), spinning, damped: w(t) = sum phi_k q_k with
  // q_k'' + 2 zeta_k w_k q_k' + w_k^2 q_k = -(phi_k' M e) a(t), zeta_k = alpha / 2 w_k + beta w_k / 2
  FeDiskParams p = cml_disk(2, 6, 2 * pi * 7200 / 60);
  p.rayleigh_alpha = 25, p.rayleigh_beta = 1e-7;  // the CML Air sample's disk_M_damp, disk_K_damp
  FeDisk disk(p);
  const DiskModalResult all = disk.modes(disk.dof_count(), p.angular_speed);
  REQUIRE(all.converged);
  const Eigen::VectorXd gam = all.shapes.transpose() * disk.inertia_per_acceleration();
  const double T = 0.5e-3, A = 300 * 9.80665, dt = 1e-7;
  Eigen::VectorXd rim(all.shapes.cols());
  for (Eigen::Index k = 0; k < rim.size(); ++k) rim[k] = disk.sample(all.shapes.col(k), nullptr, p.outer_radius, 0.3).w;
  disk.set_state(0, Eigen::VectorXd::Zero(disk.dof_count()), Eigen::VectorXd::Zero(disk.dof_count()), {}, 0);
  double err = 0, big = 0;
  for (int k = 1; k <= 15000; ++k) {
    const double t = k * dt;
    REQUIRE(disk.step(dt, {}, t <= T ? A * std::sin(pi * t / T) : 0.0).ok);
    if (k % 50) continue;
    double ref = 0;
    for (Eigen::Index j = 0; j < rim.size(); ++j) {
      const double w = 2 * pi * all.modes[j].frequency;
      ref += rim[j] * half_sine_response(w, p.rayleigh_alpha / (2 * w) + p.rayleigh_beta * w / 2, gam[j] * A, T, t);
    }
    err = std::max(err, std::abs(disk.sample(p.outer_radius, 0.3).w - ref));
    big = std::max(big, std::abs(ref));
  }
  INFO("peak rim displacement " << big << " m, max error " << err << " m");
  // the axisymmetric modes carry the load (1.04 kHz and up): w dt <= 1e-3 for the first, Newmark phase error
  // (w dt)^2 / 12 per radian; the highest modes (w dt ~ 0.1) carry little of the load (seen 3e-7 of the peak)
  CHECK(err < 1e-5 * big);
  CHECK(big > 9.8e-5);  // above the static 300 G deflection (3 x 32.6 um): a dynamic amplification
}

TEST_CASE("The stationary-frame steady state under a fixed slider load stays put when the disk turns",
          "[disk][fedisk]") {
  // a 25 mN slider load at r = 22 mm held fixed in space while the mesh turns under it (Lagrangian time march
  // of the rotating-frame model): started from steady_state() the deflection under the load stays constant;
  // started from the quasi-static K^-1 f it rings
  FeDiskParams p = cml_disk(6, 30);
  const double crit = FeDisk(p).critical_speed(3);
  p.angular_speed = 0.5 * crit;
  FeDisk disk(p);
  const double r = 22e-3, force = -25e-3;
  auto load_at = [&](double phi) { return std::vector<DiskLoad>{DiskLoad{r, -phi, force}}; };
  const DiskSteadyState st = disk.steady_state(load_at(0), 0);
  REQUIRE(st.ok);
  const double w_steady = disk.sample(st.u, nullptr, r, 0).w;
  const double w_quasi = disk.sample(disk.static_response(load_at(0), 0), nullptr, r, 0).w;
  const double dt = 2 * pi / p.angular_speed / 2000;
  auto max_drift = [&](const Eigen::VectorXd& u0, const Eigen::VectorXd& v0) {
    disk.set_state(0, u0, v0, load_at(0), 0);
    double drift = 0;
    for (int k = 1; k <= 1000; ++k) {  // half a revolution
      REQUIRE(disk.step(dt, load_at(disk.rotation_angle() + p.angular_speed * dt), 0).ok);
      drift = std::max(drift, std::abs(disk.sample_stationary(r, 0).w - w_steady));
    }
    return drift;
  };
  const double drift_steady = max_drift(st.u, st.v);
  const double drift_quasi = max_drift(disk.static_response(load_at(0), 0), Eigen::VectorXd::Zero(disk.dof_count()));
  INFO("steady " << w_steady << " m, quasi-static " << w_quasi << " m, drift from steady " << drift_steady
                 << " m, from quasi-static " << drift_quasi << " m");
  // the spinning softens the stationary-frame response (the backward waves approach zero frequency)
  CHECK(std::abs(w_steady) > std::abs(w_quasi));
  // the mesh is invariant only under turns by whole elements: ripples at the element passing rate (seen 0.18 %)
  CHECK(drift_steady < 0.005 * std::abs(w_steady));
  CHECK(drift_quasi > 50 * drift_steady);  // seen 25 % of the deflection, 137 times the steady start's
}

TEST_CASE("The VTK snapshot holds every node with its displacement and the quads of the mesh", "[disk][fedisk]") {
  FeDiskParams p = cml_disk(2, 6, 100.0);
  FeDisk disk(p);
  const Eigen::VectorXd u = disk.static_response({DiskLoad{0.03, 0.4, -0.01}}, 0);
  disk.set_state(0, u, Eigen::VectorXd::Zero(disk.dof_count()), {DiskLoad{0.03, 0.4, -0.01}}, 0);
  REQUIRE(disk.step(1e-6, {DiskLoad{0.03, 0.4, -0.01}}, 0).ok);
  const std::string path = (std::filesystem::temp_directory_path() / "hdisim_fedisk_snapshot.vtk").string();
  disk.write_vtk(path);
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  auto at = [&](const std::string& head) {
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (lines[i].rfind(head, 0) == 0) return i;
    FAIL("no line " << head);
    return std::size_t{0};
  };
  const std::size_t pts = at("POINTS");
  CHECK(lines[pts] == "POINTS 18 double");  // 3 rings (the clamp included) x 6
  CHECK(lines[at("CELLS")] == "CELLS 12 60");
  // every point: radius and stationary angle of its node, z = the displacement there
  for (int k = 0; k < 18; ++k) {
    std::istringstream ls(lines[pts + 1 + static_cast<std::size_t>(k)]);
    double x, y, z;
    ls >> x >> y >> z;
    const int i = k / 6, j = k % 6;
    const double r = p.inner_radius + i * (p.outer_radius - p.inner_radius) / 2;
    const double th = j * pi / 3 + disk.rotation_angle();
    CHECK(std::hypot(x, y) == Approx(r).epsilon(1e-8));  // printed to 9 digits
    CHECK(std::atan2(y, x) == Approx(std::remainder(th, 2 * pi)).margin(1e-7));
    CHECK(z == Approx(disk.sample(r, j * pi / 3).w).epsilon(1e-8).margin(1e-20));
  }
  std::filesystem::remove(path);
}
