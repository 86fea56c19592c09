#include "hdi/airbearing/reynolds.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "hdi/core/error.hpp"

namespace hdi::airbearing {

const char* to_string(ConvectionScheme s) {
  switch (s) {
    case ConvectionScheme::PowerLaw: return "power-law";
    case ConvectionScheme::Upwind: return "upwind";
    case ConvectionScheme::Hybrid: return "hybrid";
    case ConvectionScheme::Central: return "central";
    case ConvectionScheme::Exponential: return "exponential";
  }
  return "?";
}
ConvectionScheme convection_scheme_from_string(const std::string& name) {
  for (auto s : {ConvectionScheme::PowerLaw, ConvectionScheme::Upwind, ConvectionScheme::Hybrid, ConvectionScheme::Central,
                 ConvectionScheme::Exponential})
    if (name == to_string(s)) return s;
  throw ConfigError(fmt::format("unknown convection scheme '{}' (power-law, upwind, hybrid, central, exponential)", name));
}
const char* to_string(SolveReport::Status s) {
  switch (s) {
    case SolveReport::Status::Converged: return "converged";
    case SolveReport::Status::MaxIterations: return "max-iterations";
    case SolveReport::Status::Diverged: return "diverged";
    case SolveReport::Status::Invalid: return "invalid";
  }
  return "?";
}

FilmField film_from_nodes(const core::Grid2D& grid, const core::Field2D& H) {
  const std::size_t nx = grid.nx(), ny = grid.ny();
  if (H.nx() != nx || H.ny() != ny)
    throw ConfigError(fmt::format("film field is {} x {} but the grid is {} x {}", H.nx(), H.ny(), nx, ny));
  FilmField f;
  f.cell = H.values();
  f.east_h.resize((nx - 1) * ny), f.east_h3.resize((nx - 1) * ny);
  f.north_h.resize(nx * (ny - 1)), f.north_h3.resize(nx * (ny - 1));
  auto harm3 = [](double a, double b) {
    const double a3 = a * a * a, b3 = b * b * b;
    return 2 * a3 * b3 / (a3 + b3);
  };
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      f.east_h[i + (nx - 1) * j] = 0.5 * (H(i, j) + H(i + 1, j));
      f.east_h3[i + (nx - 1) * j] = harm3(H(i, j), H(i + 1, j));
    }
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      f.north_h[i + nx * j] = 0.5 * (H(i, j) + H(i, j + 1));
      f.north_h3[i + nx * j] = harm3(H(i, j), H(i, j + 1));
    }
  return f;
}

void ReynoldsProblem::set_uniform_bearing_number(double lx, double ly) {
  const std::size_t nx = grid.nx(), ny = grid.ny();
  lambda_x.assign((nx - 1) * ny, lx);
  lambda_y.assign(nx * (ny - 1), ly);
}

std::vector<std::string> ReynoldsProblem::validate() const {
  std::vector<std::string> out;
  const std::size_t nx = grid.nx(), ny = grid.ny();
  if (nx < 3 || ny < 3) out.push_back(fmt::format("grid must have at least 3 x 3 nodes, got {} x {}", nx, ny));
  if (!out.empty()) return out;
  auto check = [&](const std::vector<double>& v, std::size_t n, const char* name, bool positive) {
    if (v.size() != n) {
      out.push_back(fmt::format("{} has {} values, expected {}", name, v.size(), n));
      return;
    }
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k]) || (positive && !(v[k] > 0))) {
        out.push_back(fmt::format("{}[{}] = {:g} must be {}", name, k, v[k], positive ? "finite and > 0" : "finite"));
        return;
      }
  };
  check(film.cell, nx * ny, "film.cell", true);
  check(film.east_h, (nx - 1) * ny, "film.east_h", true);
  check(film.east_h3, (nx - 1) * ny, "film.east_h3", true);
  check(film.north_h, nx * (ny - 1), "film.north_h", true);
  check(film.north_h3, nx * (ny - 1), "film.north_h3", true);
  check(lambda_x, (nx - 1) * ny, "lambda_x", false);
  check(lambda_y, nx * (ny - 1), "lambda_y", false);
  if (!(D0 > 0) || !std::isfinite(D0)) out.push_back(fmt::format("D0 must be > 0, got {:g}", D0));
  if (!(sigma >= 0)) out.push_back(fmt::format("sigma must be >= 0, got {:g}", sigma));
  if (sigma > 0) {
    if (!(dt > 0)) out.push_back(fmt::format("a transient problem (sigma > 0) needs dt > 0, got {:g}", dt));
    check(mass_old, nx * ny, "mass_old", true);
    if (time_scheme == TimeScheme::Bdf2) check(mass_older, nx * ny, "mass_older", true);
  }
  if (!source.empty()) check(source, nx * ny, "source", false);
  return out;
}

ReynoldsOperator::ReynoldsOperator(const ReynoldsProblem& problem)
    : own_(std::make_unique<const ReynoldsProblem>(problem)), p_(*own_) {
  init();
}
ReynoldsOperator::ReynoldsOperator(ReynoldsProblem&& problem)
    : own_(std::make_unique<const ReynoldsProblem>(std::move(problem))), p_(*own_) {
  init();
}
ReynoldsOperator::ReynoldsOperator(const ReynoldsProblem& problem, Borrow) : p_(problem) { init(); }

void ReynoldsOperator::init() {
  auto problems = p_.validate();
  if (!problems.empty()) {
    std::string msg = "invalid Reynolds problem:";
    for (auto& s : problems) msg += "\n  - " + s;
    throw ConfigError(msg);
  }
  const std::size_t nx = p_.grid.nx(), ny = p_.grid.ny();
  nx_ = nx, ny_ = ny;
  fixed_.assign(nx * ny, 0);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      fixed_[i + nx * j] = (i == 0 && p_.west == BoundaryKind::Ambient) || (i + 1 == nx && p_.east == BoundaryKind::Ambient) ||
                           (j == 0 && p_.south == BoundaryKind::Ambient) || (j + 1 == ny && p_.north == BoundaryKind::Ambient);
  const auto ex = p_.grid.x.dual_edges(), ey = p_.grid.y.dual_edges();
  sx_.resize(nx), sy_.resize(ny), dx_.resize(nx - 1), dy_.resize(ny - 1);
  for (std::size_t i = 0; i < nx; ++i) sx_[i] = ex[i + 1] - ex[i];
  for (std::size_t j = 0; j < ny; ++j) sy_[j] = ey[j + 1] - ey[j];
  for (std::size_t i = 0; i + 1 < nx; ++i) dx_[i] = p_.grid.x.spacing(i);
  for (std::size_t j = 0; j + 1 < ny; ++j) dy_[j] = p_.grid.y.spacing(j);
  area_.resize(nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) area_[i + nx * j] = sx_[i] * sy_[j];
  idx_.resize(nx - 1), idy_.resize(ny - 1);  // the Couette and Poiseuille coefficients are formed per face use
  for (std::size_t i = 0; i + 1 < nx; ++i) idx_[i] = 1.0 / dx_[i];
  for (std::size_t j = 0; j + 1 < ny; ++j) idy_[j] = 1.0 / dy_[j];
}

namespace {
// Patankar's A(|Pe|) and its derivative.
inline void weight(ConvectionScheme s, double pe, double& A, double& dA) {
  switch (s) {
    case ConvectionScheme::Upwind: A = 1, dA = 0; return;
    case ConvectionScheme::Central: A = 1 - 0.5 * pe, dA = -0.5; return;
    case ConvectionScheme::Hybrid:
      if (pe < 2) A = 1 - 0.5 * pe, dA = -0.5;
      else A = 0, dA = 0;
      return;
    case ConvectionScheme::PowerLaw:
      if (pe < 10) {
        const double t = 1 - 0.1 * pe, t2 = t * t, t4 = t2 * t2;
        A = t4 * t, dA = -0.5 * t4;
      } else {
        A = 0, dA = 0;
      }
      return;
    case ConvectionScheme::Exponential:
      if (pe < 1e-6) {
        A = 1 - 0.5 * pe, dA = -0.5;
      } else if (pe > 700) {
        A = 0, dA = 0;
      } else {
        const double em1 = std::expm1(pe);
        A = pe / em1;
        dA = (em1 - pe * (em1 + 1)) / (em1 * em1);
      }
      return;
  }
}
}  // namespace

inline ReynoldsOperator::Flux ReynoldsOperator::face(double Pa, double Pb, double F, double Dh, double c, double ds) const {
  const double Pm = 0.5 * (Pa + Pb);
  double Q, dQ;
  p_.flow.q_and_derivative(Dh * std::max(Pm, 1e-12), Q, dQ);
  const double D = Q * Pm * c, dD = c * (Q + Pm * dQ * Dh);  // diffusion coefficient over distance, d/dPm
  const double pe = D > 0 ? std::abs(F) / D : 1e300;
  double A = 1.0, dA = 0.0;
  weight(p_.scheme, pe, A, dA);
  const double coef = D * A + std::max(-F, 0.0);
  const double dcoef = dD * (A - pe * dA);  // d(D A(|F|/D))/dPm
  const double diff = Pa - Pb;
  return {ds * (F * Pa + coef * diff), ds * (F + coef + 0.5 * diff * dcoef), ds * (-coef + 0.5 * diff * dcoef)};
}

inline ReynoldsOperator::Flux ReynoldsOperator::east_face(const double* P, std::size_t i, std::size_t j) const {
  const std::size_t f = i + (nx_ - 1) * j, a = i + nx_ * j;
  const double h = p_.film.east_h[f];
  return face(P[a], P[a + 1], p_.lambda_x[f] * h, p_.D0 * h, p_.film.east_h3[f] * idx_[i], sy_[j]);
}
inline ReynoldsOperator::Flux ReynoldsOperator::north_face(const double* P, std::size_t i, std::size_t j) const {
  const std::size_t f = i + nx_ * j;
  const double h = p_.film.north_h[f];
  return face(P[f], P[f + nx_], p_.lambda_y[f] * h, p_.D0 * h, p_.film.north_h3[f] * idy_[j], sx_[i]);
}

ReynoldsOperator::Flux ReynoldsOperator::east_flux(const std::vector<double>& P, std::size_t i, std::size_t j) const {
  return east_face(P.data(), i, j);
}
ReynoldsOperator::Flux ReynoldsOperator::north_flux(const std::vector<double>& P, std::size_t i, std::size_t j) const {
  return north_face(P.data(), i, j);
}

double ReynoldsOperator::time_coefficient() const {
  if (!(p_.sigma > 0)) return 0.0;
  return p_.sigma / p_.dt * (p_.time_scheme == TimeScheme::Bdf2 ? 1.5 : 1.0);
}

// The time term and the source of node n, added to its residual r and diagonal d (c = time_coefficient()); shared
// by the residual, the line sweeps and the node residual so that all three solve the same equations.
inline void ReynoldsOperator::add_node_terms(const double* P, std::size_t n,
                                             const std::vector<double>& source, double c, double& r,
                                             double& d) const {
  if (c > 0) {
    const double m = p_.film.cell[n] * P[n];
    const double rate = p_.time_scheme == TimeScheme::Bdf2
                            ? (3 * m - 4 * p_.mass_old[n] + p_.mass_older[n]) / (2 * p_.dt)
                            : (m - p_.mass_old[n]) / p_.dt;
    r += p_.sigma * area_[n] * rate;
    d += c * area_[n] * p_.film.cell[n];
  }
  if (!source.empty()) r -= source[n];
  else if (!p_.source.empty()) r -= p_.source[n];
}

void ReynoldsOperator::check_field(const std::vector<double>& P, const std::vector<double>& source,
                                   const char* who) const {
  const std::size_t n = nx_ * ny_;
  if (P.size() != n)
    throw ConfigError(fmt::format("{}: the pressure has {} values, the {} x {} grid {}", who, P.size(), nx_, ny_, n));
  if (!source.empty() && source.size() != n)
    throw ConfigError(fmt::format("{}: the source has {} values, the {} x {} grid {}", who, source.size(), nx_, ny_, n));
}

void ReynoldsOperator::residual(const std::vector<double>& P, std::vector<double>& R,
                                const std::vector<double>& source, int threads) const {
  check_field(P, source, "residual");
  const std::size_t nx = this->nx(), ny = this->ny();
  R.resize(nx * ny);
  const double c = time_coefficient();
  const double* Pd = P.data();
  // Row by row: the east faces of row j and the north faces above it, each evaluated once; the north faces below a
  // row come from the row before, except at the first row of a block of rows, which evaluates them itself (so that
  // blocks are independent and can go to threads, with the same values).
  thread_local std::vector<double> below;  // north fluxes between rows j - 1 and j
  auto rows = [&](std::size_t j0, std::size_t j1) {
    below.resize(nx);
    for (std::size_t i = 0; i < nx; ++i) below[i] = j0 > 0 ? north_face(Pd, i, j0 - 1).J : 0.0;
    for (std::size_t j = j0; j < j1; ++j) {
      double west = 0;
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t n = i + nx * j;
        const double e = i + 1 < nx ? east_face(Pd, i, j).J : 0.0;
        const double up = j + 1 < ny ? north_face(Pd, i, j).J : 0.0;
        double r = e - west + up - below[i];
        west = e, below[i] = up;
        if (fixed(i, j)) {
          R[n] = P[n] - 1.0;
          continue;
        }
        double unused = 0;
        add_node_terms(Pd, n, source, c, r, unused);
        R[n] = r;
      }
    }
  };
  const auto parts = static_cast<std::size_t>(std::clamp<long>(threads, 1, static_cast<long>(ny / 8 + 1)));
  if (parts <= 1 || nx * ny < 16384) {
    rows(0, ny);
    return;
  }
  std::exception_ptr failure;  // an exception may not leave an OpenMP region: kept and rethrown after it
#pragma omp parallel for num_threads(static_cast<int>(parts)) schedule(static, 1)
  for (std::size_t t = 0; t < parts; ++t) {
    try {
      rows(ny * t / parts, ny * (t + 1) / parts);
    } catch (...) {
#pragma omp critical(hdi_residual_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

double ReynoldsOperator::residual_norm(const std::vector<double>& P, const std::vector<double>& source,
                                       int threads) const {
  thread_local std::vector<double> R;  // kept: a new vector per call costs its page faults
  residual(P, R, source, threads);
  double s = 0;
  for (std::size_t j = 0; j < ny(); ++j)
    for (std::size_t i = 0; i < nx(); ++i)
      if (!fixed(i, j)) s += R[i + nx() * j] * R[i + nx() * j];
  return std::sqrt(s);
}

void ReynoldsOperator::relax_block(double* P, int dir, const std::vector<double>& source, std::size_t l0,
                                   std::size_t l1) const {
  const std::size_t nx = this->nx(), ny = this->ny();
  const std::size_t nl = dir == 0 ? ny : nx, len = dir == 0 ? nx : ny;
  const double c = time_coefficient();
  thread_local std::vector<double> lo, di, up, rhs, fa, fb, fj, cj, cself, cother, dprev;
  lo.resize(len), di.resize(len), up.resize(len), rhs.resize(len);
  fa.resize(len), fb.resize(len), fj.resize(len);
  cj.resize(len), cself.resize(len), cother.resize(len), dprev.assign(len, 0.0);
  // Lines are visited in ascending order: for y lines that is downstream (the disk drags air from the leading to
  // the trailing edge); for x lines, ordering them along the weak cross flow was measured to make no difference.
  // Each cross face between consecutive lines is evaluated once, while the first of the two is relaxed (with the
  // old pressures of both); the second takes that flux updated linearly by the change just made on the first,
  // J + dJ/dP_prev * dP_prev, the Newton linearization the line solve uses anyway. This saves a third of the face
  // evaluations of a sweep; the residuals that decide convergence are always evaluated exactly.
  const double* Pd = P;
  auto east = [&](std::size_t i, std::size_t j) { return east_face(Pd, i, j); };
  auto north = [&](std::size_t i, std::size_t j) { return north_face(Pd, i, j); };
  if (l0 > 0)  // the first line of a block that is not the first: the faces toward the line before, unchanged
    for (std::size_t k = 0; k < len; ++k) {
      const Flux f = dir == 0 ? north(k, l0 - 1) : east(l0 - 1, k);
      cj[k] = f.J, cself[k] = f.dJa, cother[k] = f.dJb;
    }
  for (std::size_t l = l0; l < l1; ++l) {
    const bool has_prev = l > 0, has_next = l + 1 < nl;
    auto node = [&](std::size_t k) { return dir == 0 ? k + nx * l : l + nx * k; };
    auto is_fixed = [&](std::size_t k) { return dir == 0 ? fixed(k, l) : fixed(l, k); };
    // Line faces (along the line): flux between k and k+1.
    for (std::size_t k = 0; k + 1 < len; ++k) {
      Flux f = dir == 0 ? east(k, l) : north(l, k);
      fj[k] = f.J, fa[k] = f.dJa, fb[k] = f.dJb;
    }
    bool any = false;
    for (std::size_t k = 0; k < len; ++k) {
      const std::size_t n = node(k);
      // The face toward the next line, needed there even where this node is fixed.
      double jn = 0, dn_self = 0, dn_other = 0;
      if (has_next) {
        const Flux f = dir == 0 ? north(k, l) : east(l, k);
        jn = f.J, dn_self = f.dJa, dn_other = f.dJb;
      }
      double jp = 0, dp_other = 0;  // the face toward the previous line, from the cache
      if (has_prev) jp = cj[k] + cself[k] * dprev[k], dp_other = cother[k];
      if (has_next) cj[k] = jn, cself[k] = dn_self, cother[k] = dn_other;
      if (is_fixed(k)) {
        lo[k] = up[k] = 0, di[k] = 1, rhs[k] = 0;
        continue;
      }
      any = true;
      double r = 0, d = 0;
      if (k + 1 < len) r += fj[k], d += fa[k];
      if (k > 0) r -= fj[k - 1], d -= fb[k - 1];
      lo[k] = k > 0 ? -fa[k - 1] : 0.0;
      up[k] = k + 1 < len ? fb[k] : 0.0;
      // Cross faces: neighbours on adjacent lines are frozen.
      if (has_next) r += jn, d += dn_self;
      if (has_prev) r -= jp, d -= dp_other;
      add_node_terms(P, n, source, c, r, d);
      di[k] = d, rhs[k] = -r;
    }
    if (!any) {
      std::fill(dprev.begin(), dprev.end(), 0.0);
      continue;
    }
    // Thomas algorithm (the line matrix is an M-matrix for monotone schemes; guard tiny pivots anyway).
    // di holds the reciprocal pivots, so each node costs one division.
    di[0] = 1.0 / di[0];
    for (std::size_t k = 1; k < len; ++k) {
      const double m = lo[k] * di[k - 1];
      di[k] = 1.0 / (di[k] - m * up[k - 1]);
      rhs[k] -= m * rhs[k - 1];
    }
    rhs[len - 1] *= di[len - 1];
    for (std::size_t k = len - 1; k-- > 0;) rhs[k] = (rhs[k] - up[k] * rhs[k + 1]) * di[k];
    for (std::size_t k = 0; k < len; ++k) {
      const std::size_t n = node(k);
      double dp = rhs[k];
      if (!std::isfinite(dp) || is_fixed(k)) dp = 0.0;
      // keep the pressure positive: never remove more than 90 % of it in one update
      if (P[n] + dp < 0.1 * P[n]) dp = -0.9 * P[n];
      P[n] += dp;
      dprev[k] = dp;
    }
  }
}

void ReynoldsOperator::relax_lines(std::vector<double>& P, int dir, const std::vector<double>& source, int blocks,
                                   int threads) const {
  check_field(P, source, "line relaxation");
  if (dir != 0 && dir != 1) throw ConfigError(fmt::format("line relaxation: dir = {}: must be 0 (x) or 1 (y)", dir));
  const std::size_t nl = dir == 0 ? ny() : nx();
  const auto nb = static_cast<std::size_t>(std::clamp<long>(blocks, 1, std::max<long>(1, static_cast<long>(nl / 4))));
  if (nb <= 1) {
    relax_block(P.data(), dir, source, 0, nl);
    return;
  }
  // Block 0 relaxes P itself; every other block relaxes its own copy of its lines and the two lines around them,
  // all taken before any block starts, and its lines are copied back when all blocks are done (the block before
  // reads the old pressures of this block's first line from P meanwhile). Every block thus starts from the same
  // pressures whatever the number of threads.
  thread_local std::vector<std::vector<double>> copies;
  if (copies.size() < nb) copies.resize(nb);
  auto first = [&](std::size_t b) { return nl * b / nb; };
  auto copy_lines = [&](const double* from, double* to, std::size_t a, std::size_t e) {
    if (dir == 0) {
      std::copy(from + nx() * a, from + nx() * e, to + nx() * a);
    } else {
      for (std::size_t j = 0; j < ny(); ++j) std::copy(from + a + nx() * j, from + e + nx() * j, to + a + nx() * j);
    }
  };
  for (std::size_t b = 1; b < nb; ++b)  // sized here: nothing may throw inside the parallel region
    if (copies[b].size() < P.size()) copies[b].resize(P.size());  // (never shrunk: regrowing zero-fills)
  std::vector<double>* cp = copies.data();
  const int nt = std::clamp(threads, 1, static_cast<int>(nb));
  std::exception_ptr failure;  // an exception may not leave an OpenMP region: kept and rethrown after it
#pragma omp parallel num_threads(nt)
  {
#pragma omp for schedule(static, 1)
    for (std::size_t b = 1; b < nb; ++b)  // all copies are taken before any block changes P
      copy_lines(P.data(), cp[b].data(), first(b) - 1, std::min(first(b + 1) + 1, nl));
#pragma omp for schedule(static, 1)
    for (std::size_t b = 0; b < nb; ++b) {
      try {
        relax_block(b == 0 ? P.data() : cp[b].data(), dir, source, first(b), first(b + 1));
      } catch (...) {
#pragma omp critical(hdi_relax_lines_failure)
        if (!failure) failure = std::current_exception();
      }
    }
#pragma omp for schedule(static, 1)
    for (std::size_t b = 1; b < nb; ++b) copy_lines(cp[b].data(), P.data(), first(b), first(b + 1));
  }
  if (failure) std::rethrow_exception(failure);
}

double ReynoldsOperator::node_residual(const std::vector<double>& P, std::size_t i, std::size_t j,
                                       const std::vector<double>& source, double d[5]) const {
  const std::size_t nx = this->nx(), ny = this->ny(), n = i + nx * j;
  double r = 0;
  for (int k = 0; k < 5; ++k) d[k] = 0;
  if (i > 0) {
    const Flux f = east_flux(P, i - 1, j);
    r -= f.J, d[0] -= f.dJb, d[1] -= f.dJa;
  }
  if (i + 1 < nx) {
    const Flux f = east_flux(P, i, j);
    r += f.J, d[0] += f.dJa, d[2] += f.dJb;
  }
  if (j > 0) {
    const Flux f = north_flux(P, i, j - 1);
    r -= f.J, d[0] -= f.dJb, d[3] -= f.dJa;
  }
  if (j + 1 < ny) {
    const Flux f = north_flux(P, i, j);
    r += f.J, d[0] += f.dJa, d[4] += f.dJb;
  }
  add_node_terms(P.data(), n, source, time_coefficient(), r, d[0]);
  return r;
}

void ReynoldsOperator::jacobian(const std::vector<double>& P, std::vector<int>& rows, std::vector<int>& cols,
                                std::vector<double>& vals) const {
  check_field(P, {}, "jacobian");
  const std::size_t nx = this->nx(), ny = this->ny();
  rows.clear(), cols.clear(), vals.clear();
  auto add = [&](std::size_t r, std::size_t c, double v) {
    if (fixed(r % nx, r / nx)) return;
    rows.push_back(static_cast<int>(r)), cols.push_back(static_cast<int>(c)), vals.push_back(v);
  };
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      const std::size_t a = i + nx * j, b = a + 1;
      Flux f = east_flux(P, i, j);
      add(a, a, f.dJa), add(a, b, f.dJb), add(b, a, -f.dJa), add(b, b, -f.dJb);
    }
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t a = i + nx * j, b = a + nx;
      Flux f = north_flux(P, i, j);
      add(a, a, f.dJa), add(a, b, f.dJb), add(b, a, -f.dJa), add(b, b, -f.dJb);
    }
  const double c = time_coefficient();
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t n = i + nx * j;
      if (fixed(i, j)) {
        rows.push_back(static_cast<int>(n)), cols.push_back(static_cast<int>(n)), vals.push_back(1.0);
      } else if (c > 0) {
        add(n, n, c * area_[n] * p_.film.cell[n]);
      }
    }
}

double ReynoldsOperator::boundary_outflow(const std::vector<double>& P) const {
  check_field(P, {}, "boundary outflow");
  const std::size_t nx = this->nx(), ny = this->ny();
  // Flux leaving the unknown region through the faces into fixed nodes, plus nothing through symmetry sides.
  double out = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      const bool fa = fixed(i, j), fb = fixed(i + 1, j);
      if (fa == fb) continue;
      const double J = east_flux(P, i, j).J;
      out += fb ? J : -J;
    }
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const bool fa = fixed(i, j), fb = fixed(i, j + 1);
      if (fa == fb) continue;
      const double J = north_flux(P, i, j).J;
      out += fb ? J : -J;
    }
  return out;
}

PressureForces pressure_forces(const ReynoldsOperator& op, const std::vector<double>& P) {
  op.check_field(P, {}, "pressure forces");
  const auto& grid = op.problem().grid;
  PressureForces f;
  double px = 0, py = 0, nxm = 0, nym = 0;
  f.p_max = 0;
  for (std::size_t j = 0; j < grid.ny(); ++j)
    for (std::size_t i = 0; i < grid.nx(); ++i) {
      const std::size_t n = i + grid.nx() * j;
      const double a = op.area(n), d = P[n] - 1.0, x = grid.x[i], y = grid.y[j];
      f.total += d * a, f.first_x += d * a * x, f.first_y += d * a * y;
      if (d > 0) f.positive += d * a, px += d * a * x, py += d * a * y;
      else f.negative += d * a, nxm += d * a * x, nym += d * a * y;
      f.p_max = std::max(f.p_max, P[n]);
    }
  if (f.total != 0) f.x_center = f.first_x / f.total, f.y_center = f.first_y / f.total;
  if (f.positive != 0) f.x_center_pos = px / f.positive, f.y_center_pos = py / f.positive;
  if (f.negative != 0) f.x_center_neg = nxm / f.negative, f.y_center_neg = nym / f.negative;
  return f;
}

namespace {
// Shear the slider exerts on the film at the faces (the reference's CShear / PShear sign): Couette
// -Lambda / (6 H (1 + 2 Kn)), Kn the local Knudsen number at the face's mean pressure, for every flow model (the
// continuum model included: the slip form joins mu U / h to the free-molecular value and so stays finite where a
// contact run clamps the film to a tenth of a nanometre), and Poiseuille (H / 2) dP/ds.
struct FaceShear {
  double couette, poiseuille;
};
inline FaceShear face_shear(const ReynoldsProblem& p, double lambda, double h, double Pa, double Pb, double ds) {
  const double Pm = std::max(0.5 * (Pa + Pb), 1e-12);
  const double kn = 0.5 * 1.7724538509055160 / (p.D0 * Pm * h);
  return {-lambda / (6 * h * (1 + 2 * kn)), 0.5 * h * (Pb - Pa) / ds};
}
}  // namespace

FlowFields flow_fields(const ReynoldsOperator& op, const std::vector<double>& P, const DragSettings& drag) {
  op.check_field(P, {}, "flow fields");
  const auto& p = op.problem();
  const bool reference = drag.model == DragModel::Reference;
  const double kn_a = 0.5 * 1.7724538509055160 / p.D0 * drag.slip_sigma;  // sigma lambda_a / hm
  auto face_shear = [&](const ReynoldsProblem& q, double lambda, double h, double Pa, double Pb, double ds) {
    FaceShear s = hdi::airbearing::face_shear(q, lambda, h, Pa, Pb, ds);
    if (reference) s.couette = -lambda / (6 * h * (1 + 2 * kn_a / h));
    return s;
  };
  const std::size_t nx = op.nx(), ny = op.ny();
  const auto ex = p.grid.x.dual_edges(), ey = p.grid.y.dual_edges();
  FlowFields f;
  f.east_flow.resize((nx - 1) * ny), f.couette_x.resize((nx - 1) * ny), f.poiseuille_x.resize((nx - 1) * ny);
  f.north_flow.resize(nx * (ny - 1)), f.couette_y.resize(nx * (ny - 1)), f.poiseuille_y.resize(nx * (ny - 1));
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      const std::size_t k = i + (nx - 1) * j, a = i + nx * j, b = a + 1;
      const auto s = face_shear(p, p.lambda_x[k], p.film.east_h[k], P[a], P[b], p.grid.x.spacing(i));
      f.east_flow[k] = op.east_flux(P, i, j).J;
      f.couette_x[k] = s.couette, f.poiseuille_x[k] = s.poiseuille;
      f.shear_force_x += (s.couette + s.poiseuille) * p.grid.x.spacing(i) * (ey[j + 1] - ey[j]);
    }
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t k = i + nx * j, a = k, b = k + nx;
      const auto s = face_shear(p, p.lambda_y[k], p.film.north_h[k], P[a], P[b], p.grid.y.spacing(j));
      f.north_flow[k] = op.north_flux(P, i, j).J;
      f.couette_y[k] = s.couette, f.poiseuille_y[k] = s.poiseuille;
      f.shear_force_y += (s.couette + s.poiseuille) * p.grid.y.spacing(j) * (ex[i + 1] - ex[i]);
    }
  return f;
}

SliderDrag slider_drag(const ReynoldsOperator& op, const std::vector<double>& P, const DragSettings& settings) {
  op.check_field(P, {}, "slider drag");
  if (!(settings.slip_sigma >= 0) || !std::isfinite(settings.slip_sigma))
    throw ConfigError(fmt::format("slider drag: the slip coefficient sigma must be finite and >= 0, got {:g}",
                                  settings.slip_sigma));
  const auto& p = op.problem();
  const std::size_t nx = op.nx(), ny = op.ny();
  const auto ex = p.grid.x.dual_edges(), ey = p.grid.y.dual_edges();
  const bool reference = settings.model == DragModel::Reference;
  // Ambient Knudsen number lambda_a / h = (sqrt(pi) / 2) / (D0 H), times the slip coefficient.
  const double kn_a = 0.5 * 1.7724538509055160 / p.D0 * settings.slip_sigma;
  // Per face: reference = Couette stress with the ambient slip - (H/2) dP/ds; consistent = the local-slip Couette
  // stress + (H/2) dP/ds (shear plus the pressure's push).
  auto per_face = [&](double lambda, double h, double Pa, double Pb, double ds) {
    if (reference) return lambda / (6 * h * (1 + 2 * kn_a / h)) - 0.5 * h * (Pb - Pa) / ds;
    const auto s = face_shear(p, lambda, h, Pa, Pb, ds);
    return -s.couette + s.poiseuille;
  };
  SliderDrag d;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      const std::size_t k = i + (nx - 1) * j, a = i + nx * j;
      d.x += per_face(p.lambda_x[k], p.film.east_h[k], P[a], P[a + 1], p.grid.x.spacing(i)) * p.grid.x.spacing(i) *
             (ey[j + 1] - ey[j]);
    }
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t k = i + nx * j;
      d.y += per_face(p.lambda_y[k], p.film.north_h[k], P[k], P[k + nx], p.grid.y.spacing(j)) * p.grid.y.spacing(j) *
             (ex[i + 1] - ex[i]);
    }
  return d;
}

}  // namespace hdi::airbearing
