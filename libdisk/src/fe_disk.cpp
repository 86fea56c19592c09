// FE spinning disk: bicubic Hermite (Bogner-Fox-Schmit) Kirchhoff elements on a polar mesh, membrane stiffening
// of the spinning stresses, shift-invert subspace iteration for the modes, Newmark in relative coordinates.
#include "hdi/disk/fe_disk.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <random>

#include "hdi/core/error.hpp"
#include "util.hpp"

namespace hdi::disk {
namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kMaxElements = 250000;  // 1e6 DOFs: a sparse LDL' of a few GB
using SpMat = Eigen::SparseMatrix<double>;
using Mat16 = Eigen::Matrix<double, 16, 16>;
using Vec16 = Eigen::Matrix<double, 16, 1>;

bool finite_positive(double x) { return std::isfinite(x) && x > 0; }

/// Gauss-Legendre points and weights on [0, 1] (Newton on P_n from the Chebyshev guess).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n), w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      const double pn = n == 1 ? z : p1, pm = n == 1 ? 1.0 : p0;
      dp = n * (z * pn - pm) / (z * z - 1);
      const double dz = pn / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = 0.5 * (1 - z);
    w[i] = 1.0 / ((1 - z * z) * dp * dp);  // 2 / ((1 - z^2) P'^2) on [-1, 1], halved for [0, 1]
  }
}

/// Cubic Hermite functions on an element of length h at xi in [0, 1]: value, d/dx, d2/dx2 of
/// (value at node 0, slope at node 0, value at node 1, slope at node 1).
struct Hermite {
  std::array<double, 4> f, d, dd;
};
Hermite hermite(double s, double h) {
  Hermite r;
  const double s2 = s * s, s3 = s2 * s;
  r.f = {1 - 3 * s2 + 2 * s3, h * (s - 2 * s2 + s3), 3 * s2 - 2 * s3, h * (-s2 + s3)};
  r.d = {(-6 * s + 6 * s2) / h, 1 - 4 * s + 3 * s2, (6 * s - 6 * s2) / h, -2 * s + 3 * s2};
  r.dd = {(-6 + 12 * s) / (h * h), (-4 + 6 * s) / h, (6 - 12 * s) / (h * h), (-2 + 6 * s) / h};
  return r;
}

/// The 16 element functions and their derivatives at one point. Local DOF 4 k + c: node k = a + 2 b (a the
/// radial, b the angular end), c = 0 w, 1 w_r, 2 w_theta, 3 w_r theta.
struct Shape {
  Vec16 n, nr, nt, nrr, nrt, ntt;
};
Shape shape(const Hermite& hr, const Hermite& ht) {
  Shape s;
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 4; ++c) {
        const int i = 2 * a + (c & 1), j = 2 * b + (c >> 1), l = 4 * (a + 2 * b) + c;
        s.n[l] = hr.f[i] * ht.f[j];
        s.nr[l] = hr.d[i] * ht.f[j];
        s.nt[l] = hr.f[i] * ht.d[j];
        s.nrr[l] = hr.dd[i] * ht.f[j];
        s.nrt[l] = hr.d[i] * ht.d[j];
        s.ntt[l] = hr.f[i] * ht.dd[j];
      }
  return s;
}
}  // namespace

std::vector<std::string> FeDiskParams::validate() const {
  std::vector<std::string> p;
  auto positive = [&](double v, const char* name, const char* unit) {
    if (!finite_positive(v)) p.push_back(fmt::format("disk: {} = {:g} {} (allowed: finite, > 0)", name, v, unit));
  };
  positive(inner_radius, "inner_radius", "m");
  positive(outer_radius, "outer_radius", "m");
  positive(thickness, "thickness", "m");
  positive(youngs_modulus, "youngs_modulus", "Pa");
  positive(density, "density", "kg/m^3");
  if (finite_positive(inner_radius) && finite_positive(outer_radius) && !(outer_radius > inner_radius))
    p.push_back(fmt::format("disk: outer_radius = {:g} m does not exceed inner_radius = {:g} m", outer_radius,
                            inner_radius));
  if (!(std::isfinite(poisson_ratio) && poisson_ratio > -1 && poisson_ratio < 0.5))
    p.push_back(fmt::format("disk: poisson_ratio = {:g} (allowed: -1 < nu < 0.5)", poisson_ratio));
  if (radial_elements < 1) p.push_back(fmt::format("disk: radial_elements = {} (allowed: >= 1)", radial_elements));
  if (angular_elements < 3)
    p.push_back(fmt::format("disk: angular_elements = {} (allowed: >= 3)", angular_elements));
  if (radial_elements >= 1 && angular_elements >= 3 &&
      static_cast<double>(radial_elements) * angular_elements > kMaxElements)
    p.push_back(fmt::format("disk: radial_elements x angular_elements = {} x {} (allowed: at most {:g} elements, "
                            "{:g} DOFs; 10 x 36 resolves 5 nodal diameters to 0.04 %)",
                            radial_elements, angular_elements, kMaxElements, 4 * kMaxElements));
  if (!(std::isfinite(angular_speed) && angular_speed >= 0))
    p.push_back(fmt::format("disk: angular_speed = {:g} rad/s (allowed: finite, >= 0)", angular_speed));
  if (!(std::isfinite(rayleigh_alpha) && rayleigh_alpha >= 0))
    p.push_back(fmt::format("disk: rayleigh_alpha = {:g} 1/s (allowed: finite, >= 0)", rayleigh_alpha));
  if (!(std::isfinite(rayleigh_beta) && rayleigh_beta >= 0))
    p.push_back(fmt::format("disk: rayleigh_beta = {:g} s (allowed: finite, >= 0)", rayleigh_beta));
  if (!(std::isfinite(newmark_gamma) && newmark_gamma >= 0.5 && newmark_gamma <= 1))
    p.push_back(fmt::format("disk: newmark_gamma = {:g} (allowed: 0.5 <= gamma <= 1)", newmark_gamma));
  if (!(std::isfinite(newmark_beta) && newmark_beta > 0 && newmark_beta <= 0.5))
    p.push_back(fmt::format("disk: newmark_beta = {:g} (allowed: 0 < beta <= 0.5)", newmark_beta));
  else if (std::isfinite(newmark_gamma) &&
           newmark_beta < 0.25 * (newmark_gamma + 0.5) * (newmark_gamma + 0.5) * (1 - 1e-12))
    p.push_back(fmt::format("disk: newmark_beta = {:g} < (gamma + 1/2)^2 / 4 = {:g} (not unconditionally stable)",
                            newmark_beta, 0.25 * (newmark_gamma + 0.5) * (newmark_gamma + 0.5)));
  return p;
}

struct FeDisk::Impl {
  FeDiskParams p;
  int nr = 0, nt = 0, ndof = 0;
  double hr = 0, ht = 0, flex = 0;
  double stress_a = 0, stress_b = 0;  // sigma_r = (A - B / r^2 - (3 + nu) rho r^2 / 8) omega^2, per omega^2
  SpMat m, kb, ks, k;
  SpMat mt, gy;  // rho h int N_t N_t' dA and rho h int N N_t' dA: the Eulerian (stationary-frame) terms
  Eigen::VectorXd me;  // M e of the full mesh (clamped ring included) on the free DOFs: int rho h N dA
  // time integration
  double t = 0, phi = 0;
  Eigen::VectorXd u, v, a;
  double dt_cached = -1;
  SpMat keff;
  Eigen::SimplicialLDLT<SpMat> keff_ldlt;

  int node_index(int i, int j) const { return i == 0 ? -1 : (i - 1) * nt + (j % nt + nt) % nt; }
  std::array<int, 16> element_dofs(int ie, int je) const {
    std::array<int, 16> g{};
    for (int b = 0; b < 2; ++b)
      for (int a2 = 0; a2 < 2; ++a2) {
        const int node = node_index(ie + a2, je + b);
        for (int c = 0; c < 4; ++c) g[4 * (a2 + 2 * b) + c] = node < 0 ? -1 : 4 * node + c;
      }
    return g;
  }
  MembraneStress stress(double r, double omega) const {
    const double w2 = omega * omega, nu = p.poisson_ratio, rho = p.density;
    return {w2 * (stress_a - stress_b / (r * r) - (3 + nu) * rho * r * r / 8),
            w2 * (stress_a + stress_b / (r * r) - (1 + 3 * nu) * rho * r * r / 8)};
  }
  void assemble();
  // Element (ie, je) containing (r, theta) and the local coordinates.
  void locate(double r, double theta, int& ie, int& je, double& s, double& q) const {
    const double x = std::clamp((r - p.inner_radius) / hr, 0.0, static_cast<double>(nr));
    ie = std::min(static_cast<int>(x), nr - 1);
    s = x - ie;
    double th = std::fmod(theta, 2 * kPi);
    if (th < 0) th += 2 * kPi;
    const double y = th / ht;
    je = std::min(static_cast<int>(y), nt - 1);
    q = std::clamp(y - je, 0.0, 1.0);
  }
};

void FeDisk::Impl::assemble() {
  const double ri = p.inner_radius, nu = p.poisson_ratio, h = p.thickness;
  flex = p.youngs_modulus * h * h * h / (12 * (1 - nu * nu));
  // stresses per omega^2: u(ri) = 0 and sigma_r(ro) = 0 (Timoshenko & Goodier section 32)
  {
    const double a2 = ri * ri, b2 = p.outer_radius * p.outer_radius, rho = p.density;
    stress_b = ((1 - nu * nu) * rho * a2 / 8 - (1 - nu) * (3 + nu) * rho * b2 / 8) / ((1 - nu) / b2 + (1 + nu) / a2);
    stress_a = (3 + nu) * rho * b2 / 8 + stress_b / b2;
  }
  std::vector<double> xr, wr, xt, wt;
  gauss_legendre(6, xr, wr);  // radial integrands: degree 7 polynomials times 1, 1/r, 1/r^2, 1/r^3
  gauss_legendre(4, xt, wt);  // angular integrands: polynomials of degree <= 6, exact
  std::vector<Eigen::Triplet<double>> tm, tk, ts, tmt, tg;
  me = Eigen::VectorXd::Zero(ndof);
  tm.reserve(static_cast<std::size_t>(nr) * nt * 256);
  tk.reserve(tm.capacity()), ts.reserve(tm.capacity());
  for (int ie = 0; ie < nr; ++ie) {
    // every element of a ring has the same matrices
    Mat16 me16 = Mat16::Zero(), ke16 = Mat16::Zero(), ks16 = Mat16::Zero(), mt16 = Mat16::Zero(),
          g16 = Mat16::Zero();
    Vec16 fe16 = Vec16::Zero();
    for (std::size_t qi = 0; qi < xr.size(); ++qi) {
      const double r = ri + (ie + xr[qi]) * hr;
      const Hermite fr = hermite(xr[qi], hr);
      const MembraneStress sg = stress(r, 1.0);
      for (std::size_t qj = 0; qj < xt.size(); ++qj) {
        const Shape s = shape(fr, hermite(xt[qj], ht));
        const double da = wr[qi] * wt[qj] * hr * ht * r;  // r dr dtheta
        // curvatures: w_rr, w_r / r + w_tt / r^2, twist 2 (w_rt / r - w_t / r^2)
        Eigen::Matrix<double, 3, 16> bm;
        bm.row(0) = s.nrr.transpose();
        bm.row(1) = (s.nr / r + s.ntt / (r * r)).transpose();
        bm.row(2) = (2 * (s.nrt / r - s.nt / (r * r))).transpose();
        Eigen::Matrix3d dm;
        dm << 1, nu, 0, nu, 1, 0, 0, 0, (1 - nu) / 2;
        ke16.noalias() += (flex * da) * bm.transpose() * dm * bm;
        me16.noalias() += (p.density * h * da) * s.n * s.n.transpose();
        fe16 += (p.density * h * da) * s.n;
        mt16.noalias() += (p.density * h * da) * s.nt * s.nt.transpose();
        g16.noalias() += (p.density * h * da) * s.n * s.nt.transpose();
        ks16.noalias() += (h * da) * (sg.radial * s.nr * s.nr.transpose() +
                                      sg.circumferential / (r * r) * s.nt * s.nt.transpose());
      }
    }
    for (int je = 0; je < nt; ++je) {
      const auto g = element_dofs(ie, je);
      for (int i = 0; i < 16; ++i) {
        if (g[i] < 0) continue;
        me[g[i]] += fe16[i];
        for (int j = 0; j < 16; ++j) {
          if (g[j] < 0) continue;
          tm.emplace_back(g[i], g[j], me16(i, j));
          tk.emplace_back(g[i], g[j], ke16(i, j));
          ts.emplace_back(g[i], g[j], ks16(i, j));
          tmt.emplace_back(g[i], g[j], mt16(i, j));
          tg.emplace_back(g[i], g[j], g16(i, j));
        }
      }
    }
  }
  m.resize(ndof, ndof), kb.resize(ndof, ndof), ks.resize(ndof, ndof);
  m.setFromTriplets(tm.begin(), tm.end());
  kb.setFromTriplets(tk.begin(), tk.end());
  ks.setFromTriplets(ts.begin(), ts.end());
  mt.resize(ndof, ndof), gy.resize(ndof, ndof);
  mt.setFromTriplets(tmt.begin(), tmt.end());
  gy.setFromTriplets(tg.begin(), tg.end());
  k = kb + (p.angular_speed * p.angular_speed) * ks;
}

FeDisk::FeDisk(FeDiskParams params) : d_(std::make_unique<Impl>()) {
  detail::throw_if_problems("FeDiskParams", params.validate());
  d_->p = params;
  d_->nr = params.radial_elements, d_->nt = params.angular_elements;
  d_->ndof = 4 * d_->nr * d_->nt;
  d_->hr = (params.outer_radius - params.inner_radius) / d_->nr;
  d_->ht = 2 * kPi / d_->nt;
  d_->assemble();
  d_->u = d_->v = d_->a = Eigen::VectorXd::Zero(d_->ndof);
}
FeDisk::~FeDisk() = default;
FeDisk::FeDisk(FeDisk&&) noexcept = default;
FeDisk& FeDisk::operator=(FeDisk&&) noexcept = default;

const FeDiskParams& FeDisk::params() const noexcept { return d_->p; }
int FeDisk::dof_count() const noexcept { return d_->ndof; }
double FeDisk::flexural_rigidity() const noexcept { return d_->flex; }
const SpMat& FeDisk::mass() const noexcept { return d_->m; }
const SpMat& FeDisk::bending_stiffness() const noexcept { return d_->kb; }
const SpMat& FeDisk::stress_stiffness_per_speed2() const noexcept { return d_->ks; }
const SpMat& FeDisk::stiffness() const noexcept { return d_->k; }
const Eigen::VectorXd& FeDisk::inertia_per_acceleration() const noexcept { return d_->me; }
MembraneStress FeDisk::membrane_stress(double r, double omega) const { return d_->stress(r, omega); }
int FeDisk::node_count() const noexcept { return d_->nr * d_->nt; }
double FeDisk::node_radius(int node) const { return d_->p.inner_radius + (node / d_->nt + 1) * d_->hr; }
double FeDisk::node_angle(int node) const { return (node % d_->nt) * d_->ht; }
double FeDisk::time() const noexcept { return d_->t; }
double FeDisk::rotation_angle() const noexcept { return d_->phi; }
const Eigen::VectorXd& FeDisk::displacement() const noexcept { return d_->u; }
const Eigen::VectorXd& FeDisk::velocity() const noexcept { return d_->v; }
const Eigen::VectorXd& FeDisk::acceleration() const noexcept { return d_->a; }
double FeDisk::energy() const { return 0.5 * d_->v.dot(d_->m * d_->v) + 0.5 * d_->u.dot(d_->k * d_->u); }

DiskModalResult FeDisk::modes(int count, double omega) const {
  const Impl& d = *d_;
  DiskModalResult res;
  count = std::clamp(count, 1, d.ndof);
  const int q = std::min(d.ndof, std::max(2 * count, count + 8));
  const SpMat k = d.kb + (omega * omega) * d.ks;
  Eigen::SimplicialLDLT<SpMat> ldlt(k);  // K is positive definite: the plate is clamped
  if (ldlt.info() != Eigen::Success) throw NumericalError("FeDisk::modes: the stiffness matrix is singular");
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  Eigen::MatrixXd x(d.ndof, q);
  for (Eigen::Index j = 0; j < x.cols(); ++j)
    for (Eigen::Index i = 0; i < x.rows(); ++i) x(i, j) = dist(gen);
  Eigen::VectorXd lam_old = Eigen::VectorXd::Zero(q), lam;
  Eigen::MatrixXd vecs;
  for (int it = 1; it <= 300; ++it) {
    const Eigen::MatrixXd y = ldlt.solve(d.m * x);
    const Eigen::MatrixXd kr = y.transpose() * (k * y), mr = y.transpose() * (d.m * y);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(0.5 * (kr + kr.transpose()),
                                                                   0.5 * (mr + mr.transpose()));
    if (ges.info() != Eigen::Success) throw NumericalError("FeDisk::modes: the reduced eigenproblem failed");
    lam = ges.eigenvalues();
    x = y * ges.eigenvectors();  // M-orthonormal Ritz vectors
    res.iterations = it;
    const double change = ((lam - lam_old).head(count).cwiseAbs().array() / lam.head(count).array()).maxCoeff();
    lam_old = lam;
    if (it > 1 && change < 1e-10) {
      res.converged = true;
      break;
    }
  }
  res.shapes = x.leftCols(count);
  for (int c = 0; c < count; ++c) {
    DiskMode md;
    md.frequency = std::sqrt(std::max(lam[c], 0.0)) / (2 * kPi);
    // dominant harmonic around the outer edge
    const int rim = (d.nr - 1) * d.nt;
    double best = -1;
    for (int n = 0; n <= d.nt / 2; ++n) {
      std::complex<double> z = 0;
      for (int j = 0; j < d.nt; ++j) z += x(4 * (rim + j), c) * std::polar(1.0, -n * j * d.ht);
      if (std::abs(z) > best * (1 + 1e-9)) best = std::abs(z), md.nodal_diameters = n;
    }
    // its radial profile: projection of each ring on that harmonic, with the phase of the largest ring
    std::vector<std::complex<double>> ring(d.nr);
    std::size_t imax = 0;
    for (int i = 0; i < d.nr; ++i) {
      for (int j = 0; j < d.nt; ++j)
        ring[i] += x(4 * (i * d.nt + j), c) * std::polar(1.0, -md.nodal_diameters * j * d.ht);
      if (std::abs(ring[i]) > std::abs(ring[imax])) imax = i;
    }
    const std::complex<double> ph = std::polar(1.0, -std::arg(ring[imax]));
    const double big = std::abs(ring[imax]);
    int sign = 0;
    for (int i = 0; i < d.nr; ++i) {
      const double pr = (ring[i] * ph).real();
      if (std::abs(pr) < 1e-6 * big) continue;
      const int s = pr > 0 ? 1 : -1;
      if (sign != 0 && s != sign) ++md.nodal_circles;
      sign = s;
    }
    const double shift = md.nodal_diameters * omega / (2 * kPi);
    md.forward_frequency = md.frequency + shift;
    md.backward_frequency = md.frequency - shift;
    res.modes.push_back(md);
  }
  return res;
}

DiskMode FeDisk::fundamental_mode(int nodal_diameters, double omega) const {
  for (int count = 2 * nodal_diameters + 8;; count *= 2) {
    const DiskModalResult r = modes(count, omega);
    for (const DiskMode& md : r.modes)
      if (md.nodal_diameters == nodal_diameters && md.nodal_circles == 0) return md;
    if (count >= dof_count() || count > 256)
      throw NumericalError(fmt::format("FeDisk: no mode with {} nodal diameters and no nodal circle among the "
                                       "lowest {} (mesh of {} angular elements)",
                                       nodal_diameters, count, d_->nt));
  }
}

double FeDisk::critical_speed(int n) const {
  if (n < 1) throw ConfigError(fmt::format("FeDisk::critical_speed: nodal_diameters = {} (allowed: >= 1)", n));
  // Southwell: w(W)^2 = w0^2 + lambda W^2 with lambda nearly constant; fixed point on W = w0 / sqrt(n^2 - lambda)
  const double w0 = 2 * kPi * fundamental_mode(n, 0.0).frequency;
  double speed = w0 / n;
  for (int it = 0; it < 40; ++it) {
    const double w = 2 * kPi * fundamental_mode(n, speed).frequency;
    const double lambda = (w * w - w0 * w0) / (speed * speed);
    if (!(n * n > lambda))
      throw NumericalError(fmt::format("FeDisk: the {}-nodal-diameter mode has no critical speed (stiffening "
                                       "coefficient {:g} >= n^2)",
                                       n, lambda));
    const double next = w0 / std::sqrt(n * n - lambda);
    const bool done = std::abs(next - speed) < 1e-10 * speed;
    speed = next;
    if (done) return speed;
  }
  throw NumericalError(fmt::format("FeDisk: the critical speed of {} nodal diameters did not settle", n));
}

void FeDisk::add_loads(const std::vector<DiskLoad>& loads, Eigen::VectorXd& f) const {
  const Impl& d = *d_;
  for (const DiskLoad& l : loads) {
    int ie, je;
    double s, q;
    d.locate(l.radius, l.angle, ie, je, s, q);
    const Shape sh = shape(hermite(s, d.hr), hermite(q, d.ht));
    const auto g = d.element_dofs(ie, je);
    for (int i = 0; i < 16; ++i)
      if (g[i] >= 0) f[g[i]] += l.force * sh.n[i];
  }
}

Eigen::VectorXd FeDisk::static_response(const std::vector<DiskLoad>& loads, double base_acceleration) const {
  Eigen::VectorXd f = -base_acceleration * d_->me;
  add_loads(loads, f);
  Eigen::SimplicialLDLT<SpMat> ldlt(d_->k);
  if (ldlt.info() != Eigen::Success) throw NumericalError("FeDisk::static_response: singular stiffness");
  return ldlt.solve(f);
}

DiskSteadyState FeDisk::steady_state(const std::vector<DiskLoad>& loads, double base_acceleration) const {
  const Impl& d = *d_;
  const double w = d.p.angular_speed;
  DiskSteadyState st;
  Eigen::VectorXd f = -base_acceleration * d.me;
  add_loads(loads, f);
  const SpMat a = d.k - (w * w) * d.mt;
  Eigen::SimplicialLDLT<SpMat> ldlt(a);
  if (ldlt.info() != Eigen::Success) {
    st.message = "the stationary-frame operator K - Omega^2 M_theta is not positive definite (at or above the "
                 "lowest critical speed)";
    return st;
  }
  st.u = ldlt.solve(f);
  // rotating-frame rate of the stationary pattern: Omega dw/dtheta, projected on the element space
  Eigen::SimplicialLDLT<SpMat> mass(d.m);
  st.v = w * mass.solve(d.gy * st.u);
  st.ok = true;
  return st;
}

void FeDisk::set_state(double t, const Eigen::VectorXd& u, const Eigen::VectorXd& v,
                       const std::vector<DiskLoad>& loads, double base_acceleration) {
  Impl& d = *d_;
  if (u.size() != d.ndof || v.size() != d.ndof)
    throw ConfigError(fmt::format("FeDisk::set_state: vectors of size {} and {} (expected {})", u.size(), v.size(),
                                  d.ndof));
  d.t = t, d.phi = 0, d.u = u, d.v = v;
  Eigen::VectorXd f = -base_acceleration * d.me - d.k * u;
  if (d.p.rayleigh_alpha > 0 || d.p.rayleigh_beta > 0)
    f -= d.p.rayleigh_alpha * (d.m * v) + d.p.rayleigh_beta * (d.k * v);
  add_loads(loads, f);
  Eigen::SimplicialLDLT<SpMat> ldlt(d.m);
  d.a = ldlt.solve(f);
}

DiskStepReport FeDisk::step(double dt, const std::vector<DiskLoad>& loads_end, double base_acceleration_end) {
  Impl& d = *d_;
  DiskStepReport rep;
  if (!(std::isfinite(dt) && dt > 0)) {
    rep.ok = false, rep.message = fmt::format("disk step: dt = {:g} s (allowed: finite, > 0)", dt);
    return rep;
  }
  const double g = d.p.newmark_gamma, b = d.p.newmark_beta, al = d.p.rayleigh_alpha, be = d.p.rayleigh_beta;
  const double a0 = 1 / (b * dt * dt), a1 = g / (b * dt), a2 = 1 / (b * dt), a3 = 1 / (2 * b) - 1, a4 = g / b - 1,
               a5 = dt / 2 * (g / b - 2);
  if (dt != d.dt_cached) {
    // K_eff = K + a0 M + a1 C with C = alpha M + beta K
    d.keff = (1 + a1 * be) * d.k + (a0 + a1 * al) * d.m;
    d.keff_ldlt.compute(d.keff);
    if (d.keff_ldlt.info() != Eigen::Success) {
      rep.ok = false, rep.message = "disk step: the Newmark matrix is not positive definite";
      return rep;
    }
    d.dt_cached = dt;
  }
  Eigen::VectorXd f = -base_acceleration_end * d.me;
  add_loads(loads_end, f);
  const Eigen::VectorXd mterm = a0 * d.u + a2 * d.v + a3 * d.a;
  f += d.m * mterm;
  if (al > 0 || be > 0) {
    const Eigen::VectorXd cterm = a1 * d.u + a4 * d.v + a5 * d.a;
    f += al * (d.m * cterm) + be * (d.k * cterm);
  }
  const Eigen::VectorXd u1 = d.keff_ldlt.solve(f);
  const Eigen::VectorXd acc1 = a0 * (u1 - d.u) - a2 * d.v - a3 * d.a;
  d.v += dt * ((1 - g) * d.a + g * acc1);
  d.a = acc1;
  d.u = u1;
  d.t += dt;
  d.phi += d.p.angular_speed * dt;
  if (!d.u.allFinite()) rep.ok = false, rep.message = fmt::format("disk step: non-finite displacement at t = {:g} s", d.t);
  return rep;
}

DiskPointMotion FeDisk::sample(const Eigen::VectorXd& u, const Eigen::VectorXd* v, double r, double angle) const {
  const Impl& d = *d_;
  int ie, je;
  double s, q;
  d.locate(r, angle, ie, je, s, q);
  const Shape sh = shape(hermite(s, d.hr), hermite(q, d.ht));
  const auto g = d.element_dofs(ie, je);
  const double rr = d.p.inner_radius + (ie + s) * d.hr;
  DiskPointMotion m;
  double wt = 0;
  for (int i = 0; i < 16; ++i) {
    if (g[i] < 0) continue;
    m.w += sh.n[i] * u[g[i]];
    m.slope_r += sh.nr[i] * u[g[i]];
    wt += sh.nt[i] * u[g[i]];
    if (v) m.w_dot += sh.n[i] * (*v)[g[i]];
  }
  m.slope_t = wt / rr;
  return m;
}

void FeDisk::write_vtk(const std::string& path) const {
  const Impl& d = *d_;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw Error("cannot write " + path);
  const int rings = d.nr + 1, npts = rings * d.nt;
  std::fprintf(f, "# vtk DataFile Version 3.0\nhdisim FE disk, t = %.9g s\nASCII\nDATASET UNSTRUCTURED_GRID\n", d.t);
  std::fprintf(f, "FIELD FieldData 1\nTIME 1 1 double\n%.17g\n", d.t);
  std::fprintf(f, "POINTS %d double\n", npts);
  auto value = [&](const Eigen::VectorXd& x, int i, int j) {
    const int k = d.node_index(i, j);
    return k < 0 ? 0.0 : x[4 * k];
  };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < d.nt; ++j) {
      const double r = d.p.inner_radius + i * d.hr, th = j * d.ht + d.phi;
      std::fprintf(f, "%.9g %.9g %.9g\n", r * std::cos(th), r * std::sin(th), value(d.u, i, j));
    }
  const int cells = d.nr * d.nt;
  std::fprintf(f, "CELLS %d %d\n", cells, 5 * cells);
  for (int i = 0; i < d.nr; ++i)
    for (int j = 0; j < d.nt; ++j) {
      const int j1 = (j + 1) % d.nt;
      std::fprintf(f, "4 %d %d %d %d\n", i * d.nt + j, (i + 1) * d.nt + j, (i + 1) * d.nt + j1, i * d.nt + j1);
    }
  std::fprintf(f, "CELL_TYPES %d\n", cells);
  for (int c = 0; c < cells; ++c) std::fprintf(f, "9\n");  // VTK_QUAD
  std::fprintf(f, "POINT_DATA %d\nSCALARS w double 1\nLOOKUP_TABLE default\n", npts);
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < d.nt; ++j) std::fprintf(f, "%.9g\n", value(d.u, i, j));
  std::fprintf(f, "SCALARS w_dot double 1\nLOOKUP_TABLE default\n");
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < d.nt; ++j) std::fprintf(f, "%.9g\n", value(d.v, i, j));
  const bool ok = std::fflush(f) == 0;
  std::fclose(f);
  if (!ok) throw Error("cannot write " + path);
}

DiskPointMotion FeDisk::sample(double r, double angle) const { return sample(d_->u, &d_->v, r, angle); }

DiskPointMotion FeDisk::sample_stationary(double r, double stationary_angle) const {
  return sample(d_->u, &d_->v, r, stationary_angle - d_->phi);
}

}  // namespace hdi::disk
