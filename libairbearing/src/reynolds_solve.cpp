// Solvers of the discrete Reynolds equations: Newton + UMFPACK, and FAS multigrid with Newton line relaxation.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "hdi/airbearing/reynolds.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/interrupt.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hdi::airbearing {
namespace {
// The thread count a solve uses: the option, or OpenMP's default (1 without OpenMP).
int solver_threads(const SolverOptions& o) {
  if (o.threads > 0) return o.threads;
#ifdef _OPENMP
  return std::max(omp_get_max_threads(), 1);
#else
  return 1;
#endif
}
using Clock = std::chrono::steady_clock;

// Newton with line search on N(P) = source; returns iterations used. `scale` normalizes the residual.
SolveReport newton_direct(const ReynoldsOperator& op, std::vector<double>& P, const std::vector<double>& source,
                          double scale, double tolerance, int max_iterations) {
  SolveReport rep;
  const std::size_t n = op.nx() * op.ny();
  std::vector<double> R, Pn(n);
  std::vector<int> rows, cols;
  std::vector<double> vals;
  Eigen::SparseMatrix<double> J(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  bool analyzed = false;
  double rnorm = op.residual_norm(P, source);
  for (int it = 0;; ++it) {
    core::check_interrupt();  // between Newton steps (each a sparse factorization)
    const double rel = rnorm / scale;
    rep.history.push_back(rel);
    rep.iterations = it;
    rep.residual = rel;
    if (rel <= tolerance) {
      rep.status = SolveReport::Status::Converged;
      return rep;
    }
    if (it >= max_iterations) {
      rep.status = SolveReport::Status::MaxIterations;
      return rep;
    }
    op.residual(P, R, source);
    op.jacobian(P, rows, cols, vals);
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(vals.size());
    for (std::size_t k = 0; k < vals.size(); ++k) trip.emplace_back(rows[k], cols[k], vals[k]);
    J.setFromTriplets(trip.begin(), trip.end());
    J.makeCompressed();
    if (!analyzed) lu.analyzePattern(J), analyzed = true;
    lu.factorize(J);
    if (lu.info() != Eigen::Success) {
      rep.status = SolveReport::Status::Diverged;
      rep.message = "the Jacobian is singular (UMFPACK factorization failed)";
      return rep;
    }
    Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(R.data(), static_cast<Eigen::Index>(n));
    Eigen::VectorXd d = lu.solve(rhs);
    // A step at round-off level: the residual cannot drop further, the solution is as exact as doubles allow.
    const double dmax = d.lpNorm<Eigen::Infinity>();
    double pmax = 0;
    for (double v : P) pmax = std::max(pmax, std::abs(v));
    if (dmax <= 1e-12 * pmax) {
      for (std::size_t k = 0; k < n; ++k) P[k] += d[static_cast<Eigen::Index>(k)];
      rep.status = SolveReport::Status::Converged;
      rep.iterations = it + 1;
      rep.residual = op.residual_norm(P, source) / scale;
      rep.history.push_back(rep.residual);
      rep.message = "stopped at round-off (Newton step below 1e-12 of the pressure)";
      return rep;
    }
    // Damped step: keep P positive and require the residual to decrease.
    double lambda = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls, lambda *= 0.5) {
      bool positive = true;
      for (std::size_t k = 0; k < n; ++k) {
        Pn[k] = P[k] + lambda * d[static_cast<Eigen::Index>(k)];
        if (!(Pn[k] > 0) || !std::isfinite(Pn[k])) positive = false;
      }
      if (!positive) continue;
      const double rn = op.residual_norm(Pn, source);
      if (rn < (1 - 1e-4 * lambda) * rnorm || (rn < rnorm && ls > 8)) {
        P.swap(Pn);
        rnorm = rn;
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      if (dmax <= 1e-8 * pmax) {  // quadratic convergence has hit the round-off floor of the residual
        for (std::size_t k = 0; k < n; ++k) P[k] += d[static_cast<Eigen::Index>(k)];
        rep.status = SolveReport::Status::Converged;
        rep.message = "stopped at round-off (the residual cannot decrease further)";
        rep.iterations = it + 1;
        rep.residual = op.residual_norm(P, source) / scale;
        rep.history.push_back(rep.residual);
        return rep;
      }
      rep.status = SolveReport::Status::Diverged;
      rep.message = "Newton line search could not reduce the residual";
      rep.iterations = it + 1;
      return rep;
    }
  }
}

// ----------------------------------------------------------------------------------------------------------------
// Multigrid hierarchy
struct Transfer {  // between a fine level and the next coarser one
  std::vector<std::size_t> keep_x, keep_y;  // fine indices of the coarse nodes
  // restriction (integrated residuals): each fine index overlaps at most 2 coarse CVs
  std::vector<std::array<std::pair<std::size_t, double>, 2>> rx, ry;
  // prolongation: fine index -> coarse interval and weight of its left node
  std::vector<std::pair<std::size_t, double>> px, py;
};

std::vector<std::size_t> coarse_indices(std::size_t n) {
  std::vector<std::size_t> k;
  for (std::size_t i = 0; i < n; i += 2) k.push_back(i);
  if (k.back() != n - 1) k.push_back(n - 1);
  return k;
}

// Overlap of fine CVs with coarse CVs along one direction.
void restriction_weights(const core::Grid1D& fine, const core::Grid1D& coarse,
                         std::vector<std::array<std::pair<std::size_t, double>, 2>>& w) {
  const auto ef = fine.dual_edges(), ec = coarse.dual_edges();
  w.assign(fine.size(), {std::pair<std::size_t, double>{0, 0.0}, {0, 0.0}});
  std::size_t I = 0;
  for (std::size_t i = 0; i < fine.size(); ++i) {
    const double a = ef[i], b = ef[i + 1], len = b - a;
    while (I + 1 < coarse.size() && ec[I + 1] <= a) ++I;
    int slot = 0;
    for (std::size_t K = I; K < coarse.size() && ec[K] < b && slot < 2; ++K) {
      const double ov = std::min(b, ec[K + 1]) - std::max(a, ec[K]);
      if (ov > 0) w[i][static_cast<std::size_t>(slot++)] = {K, ov / len};
    }
  }
}

void prolongation_weights(const core::Grid1D& fine, const core::Grid1D& coarse,
                          std::vector<std::pair<std::size_t, double>>& w) {
  w.resize(fine.size());
  for (std::size_t i = 0; i < fine.size(); ++i) {
    const std::size_t I = coarse.locate(fine[i]);
    const double t = (fine[i] - coarse[I]) / coarse.spacing(I);
    w[i] = {I, 1.0 - std::clamp(t, 0.0, 1.0)};
  }
}

ReynoldsProblem coarsen(const ReynoldsProblem& f, Transfer& tr) {
  const std::size_t nx = f.grid.nx(), ny = f.grid.ny();
  tr.keep_x = coarse_indices(nx), tr.keep_y = coarse_indices(ny);
  std::vector<double> cx, cy;
  for (auto i : tr.keep_x) cx.push_back(f.grid.x[i]);
  for (auto j : tr.keep_y) cy.push_back(f.grid.y[j]);
  ReynoldsProblem c;
  c.grid = {core::Grid1D(cx), core::Grid1D(cy)};
  c.flow = f.flow, c.D0 = f.D0, c.scheme = f.scheme;
  c.west = f.west, c.east = f.east, c.south = f.south, c.north = f.north;
  c.sigma = f.sigma, c.dt = f.dt, c.time_scheme = f.time_scheme;
  const std::size_t Nx = cx.size(), Ny = cy.size();
  restriction_weights(f.grid.x, c.grid.x, tr.rx);
  restriction_weights(f.grid.y, c.grid.y, tr.ry);
  prolongation_weights(f.grid.x, c.grid.x, tr.px);
  prolongation_weights(f.grid.y, c.grid.y, tr.py);
  // Cell values: area-weighted mean of the fine CVs in the coarse CV.
  std::vector<double> wsum(Nx * Ny, 0.0);
  c.film.cell.assign(Nx * Ny, 0.0);
  std::vector<double> mo(Nx * Ny, 0.0), moo(Nx * Ny, 0.0);
  const auto efx = f.grid.x.dual_edges(), efy = f.grid.y.dual_edges();
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      for (auto [I, wx] : tr.rx[i])
        for (auto [J, wy] : tr.ry[j]) {
          const double w = wx * wy * (efx[i + 1] - efx[i]) * (efy[j + 1] - efy[j]);
          if (!(w > 0)) continue;
          const std::size_t C = I + Nx * J, F = i + nx * j;
          wsum[C] += w;
          c.film.cell[C] += w * f.film.cell[F];
          if (!f.mass_old.empty()) mo[C] += w * f.mass_old[F];
          if (!f.mass_older.empty()) moo[C] += w * f.mass_older[F];
        }
  for (std::size_t C = 0; C < Nx * Ny; ++C) {
    c.film.cell[C] /= wsum[C];
    mo[C] /= wsum[C], moo[C] /= wsum[C];
  }
  if (!f.mass_old.empty()) c.mass_old = mo;
  if (!f.mass_older.empty()) c.mass_older = moo;
  // Faces: series conductance along the path between coarse nodes, averaged over the fine lines crossing the
  // coarse face (weighted by their overlap with it).
  auto east_faces = [&](bool x_dir) {
    const std::size_t NA = x_dir ? Nx : Ny, NB = x_dir ? Ny : Nx;  // along, across
    const auto& keepA = x_dir ? tr.keep_x : tr.keep_y;
    const auto& rB = x_dir ? tr.ry : tr.rx;
    const std::size_t nb = x_dir ? ny : nx;
    std::vector<double> h((NA - 1) * NB, 0.0), h3((NA - 1) * NB, 0.0), lam((NA - 1) * NB, 0.0), ws((NA - 1) * NB, 0.0);
    const auto& ef_across = x_dir ? efy : efx;
    for (std::size_t b = 0; b < nb; ++b)
      for (std::size_t A = 0; A + 1 < NA; ++A) {
        double len = 0, res = 0, hs = 0, ls = 0;
        for (std::size_t a = keepA[A]; a < keepA[A + 1]; ++a) {
          const std::size_t F = x_dir ? a + (nx - 1) * b : b + nx * a;
          const double d = x_dir ? f.grid.x.spacing(a) : f.grid.y.spacing(a);
          const double fh3 = x_dir ? f.film.east_h3[F] : f.film.north_h3[F];
          const double fh = x_dir ? f.film.east_h[F] : f.film.north_h[F];
          const double fl = x_dir ? f.lambda_x[F] : f.lambda_y[F];
          // the flow factor's share of the conductance, at P = 1: Q(D0 h) h^3 is what the fine faces carry in series
          const double q = f.flow.q(f.D0 * fh);  // 1 for the continuum model
          len += d, res += d / (fh3 * q), hs += d * fh, ls += d * fl;
        }
        for (auto [B, wb] : rB[b]) {
          const double w = wb * (ef_across[b + 1] - ef_across[b]);
          if (!(w > 0)) continue;
          const std::size_t C = x_dir ? A + (NA - 1) * B : B + NB * A;
          ws[C] += w, h3[C] += w * len / res, h[C] += w * hs / len, lam[C] += w * ls / len;
        }
      }
    for (std::size_t C = 0; C < ws.size(); ++C) {
      h3[C] /= ws[C], h[C] /= ws[C], lam[C] /= ws[C];
      // the coarse face evaluates Q at its own mean film: divide it out so that Q h^3 matches the fine series
      h3[C] /= f.flow.q(f.D0 * h[C]);
    }
    if (x_dir) c.film.east_h = h, c.film.east_h3 = h3, c.lambda_x = lam;
    else c.film.north_h = h, c.film.north_h3 = h3, c.lambda_y = lam;
  };
  east_faces(true);
  east_faces(false);
  return c;
}

struct Level {
  std::unique_ptr<ReynoldsOperator> own;  // coarse levels own their operator; the finest is the caller's
  const ReynoldsOperator* op = nullptr;
  const ReynoldsProblem& problem() const { return op->problem(); }
  Transfer to_coarse;  // valid for all but the coarsest
  std::vector<double> P, f;
  std::vector<double> R, Pc0, Nc, e;  // scratch of the cycle on this level, kept so that cycles do not allocate
  std::vector<std::size_t> local;  // centres of the local relaxation
  std::vector<int> mark;
};

class Multigrid {
 public:
  Multigrid(const ReynoldsOperator& fine, const SolverOptions& opt) : opt_(opt), threads_(solver_threads(opt)) {
    levels_.emplace_back();
    levels_[0].op = &fine;
    while (static_cast<int>(levels_.size()) < opt.max_levels) {
      const auto& g = levels_.back().problem().grid;
      if (g.nx() <= static_cast<std::size_t>(opt.coarsest_nodes) || g.ny() <= static_cast<std::size_t>(opt.coarsest_nodes))
        break;
      Level next;
      next.own = std::make_unique<ReynoldsOperator>(coarsen(levels_.back().problem(), levels_.back().to_coarse));
      next.op = next.own.get();
      levels_.push_back(std::move(next));
    }
  }
  std::size_t count() const { return levels_.size(); }
  const ReynoldsOperator& fine_op() const { return *levels_[0].op; }

  void inject(std::size_t l) {  // P of level l+1 from level l
    auto& f = levels_[l];
    auto& c = levels_[l + 1];
    const std::size_t nx = f.problem().grid.nx(), Nx = c.problem().grid.nx(), Ny = c.problem().grid.ny();
    c.P.resize(Nx * Ny);
    for (std::size_t J = 0; J < Ny; ++J)
      for (std::size_t I = 0; I < Nx; ++I) c.P[I + Nx * J] = f.P[f.to_coarse.keep_x[I] + nx * f.to_coarse.keep_y[J]];
  }
  // Adds the bilinear interpolation of the coarse field e (size of level l+1) to level l's P.
  void prolong_add(std::size_t l, const std::vector<double>& e, bool whole_solution) {
    auto& f = levels_[l];
    const auto& tr = f.to_coarse;
    const std::size_t nx = f.problem().grid.nx(), ny = f.problem().grid.ny(), Nx = levels_[l + 1].problem().grid.nx();
    for (std::size_t j = 0; j < ny; ++j) {
      const auto [J, wy] = tr.py[j];
      const std::size_t J1 = std::min(J + 1, levels_[l + 1].problem().grid.ny() - 1);
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t n = i + nx * j;
        if (f.op->fixed(i, j)) {
          if (whole_solution) f.P[n] = 1.0;
          continue;
        }
        const auto [I, wx] = tr.px[i];
        const std::size_t I1 = std::min(I + 1, Nx - 1);
        const double v = wy * (wx * e[I + Nx * J] + (1 - wx) * e[I1 + Nx * J]) +
                         (1 - wy) * (wx * e[I + Nx * J1] + (1 - wx) * e[I1 + Nx * J1]);
        if (whole_solution) {
          f.P[n] = std::max(v, 1e-3);
        } else {
          double dp = v;
          if (f.P[n] + dp < 0.1 * f.P[n]) dp = -0.9 * f.P[n];  // positivity
          f.P[n] += dp;
        }
      }
    }
  }

  void smooth(std::size_t l, int sweeps, bool forward) {
    auto& L = levels_[l];
    const int blocks = L.op->nx() * L.op->ny() >= static_cast<std::size_t>(std::max(opt_.block_min_nodes, 0))
                           ? opt_.sweep_blocks
                           : 1;
    for (int s = 0; s < sweeps; ++s) {
      L.op->relax_lines(L.P, forward ? 0 : 1, L.f, blocks, threads_);
      L.op->relax_lines(L.P, forward ? 1 : 0, L.f, blocks, threads_);
    }
  }

  // Local relaxation (see SolverOptions::local_share): each of the nodes holding a large share of the squared
  // residual gets the 5 x 5 patch around it solved by Newton steps with a dense LU (the pressures outside held), on
  // every level but the coarsest; R is then brought up to date on the 7 x 7 patches. Measured on tfc3
  // (docs/reynolds.md): without it the residual left after a few cycles on a 1025^2 grid sits almost wholly (97 %
  // of its square on 10 nodes) at an oblique corner of the deep recess, where the alternating line sweeps and the
  // coarse corrections remove it slowly; point Newton sweeps there needed about 30 sweeps to do what the patch solve
  // does.
  void local_relax(Level& L, std::vector<double>& R) {
    const auto& op = *L.op;
    const std::size_t nx = op.nx(), ny = op.ny();
    double total = 0;
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        if (!op.fixed(i, j)) total += R[i + nx * j] * R[i + nx * j];
    if (!(total > 0)) return;
    const double limit = opt_.local_share * total;
    auto& centres = L.local;
    centres.clear();
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        if (R[i + nx * j] * R[i + nx * j] > limit && !op.fixed(i, j)) centres.push_back(i + nx * j);
    if (centres.empty()) return;
    // At most one centre per 1024 nodes of the level (at least 4), and local_centres.
    const auto most = std::clamp<std::size_t>(nx * ny / 1024, std::min<std::size_t>(4, static_cast<std::size_t>(opt_.local_centres)),
                                              static_cast<std::size_t>(opt_.local_centres));
    auto larger = [&](std::size_t a, std::size_t b) { return R[a] * R[a] > R[b] * R[b]; };
    if (centres.size() > most) {
      std::nth_element(centres.begin(), centres.begin() + static_cast<long>(most), centres.end(), larger);
      centres.resize(most);
    }
    std::sort(centres.begin(), centres.end(), larger);
    auto& local_index = L.mark;  // node -> 1 + its index in the current patch, 0 outside (kept all 0 between calls)
    if (local_index.size() != nx * ny) local_index.assign(nx * ny, 0);
    std::vector<std::size_t> nodes;
    Eigen::MatrixXd J;
    Eigen::VectorXd r;
    for (std::size_t c : centres) {
      const long ci = static_cast<long>(c % nx), cj = static_cast<long>(c / nx);
      nodes.clear();
      for (long j = std::max(0L, cj - 2); j <= std::min(static_cast<long>(ny) - 1, cj + 2); ++j)
        for (long i = std::max(0L, ci - 2); i <= std::min(static_cast<long>(nx) - 1, ci + 2); ++i) {
          const std::size_t k = static_cast<std::size_t>(i) + nx * static_cast<std::size_t>(j);
          if (!op.fixed(static_cast<std::size_t>(i), static_cast<std::size_t>(j)))
            nodes.push_back(k), local_index[k] = static_cast<int>(nodes.size());
        }
      const auto m = static_cast<Eigen::Index>(nodes.size());
      for (int step = 0; step < opt_.local_steps; ++step) {
        J.setZero(m, m), r.resize(m);
        for (Eigen::Index a = 0; a < m; ++a) {
          const std::size_t k = nodes[static_cast<std::size_t>(a)], i = k % nx, j = k / nx;
          double d[5];
          r[a] = op.node_residual(L.P, i, j, L.f, d);
          J(a, a) = d[0];
          const std::size_t nb[4] = {i > 0 ? k - 1 : k, i + 1 < nx ? k + 1 : k, j > 0 ? k - nx : k,
                                     j + 1 < ny ? k + nx : k};
          for (int q = 0; q < 4; ++q)
            if (nb[q] != k && local_index[nb[q]] > 0) J(a, local_index[nb[q]] - 1) += d[q + 1];
        }
        if (!r.allFinite() || !J.allFinite()) break;
        const Eigen::VectorXd dp = J.partialPivLu().solve(-r);
        if (!dp.allFinite()) break;
        for (Eigen::Index a = 0; a < m; ++a) {
          double& p = L.P[nodes[static_cast<std::size_t>(a)]];
          double v = dp[a];
          if (p + v < 0.1 * p) v = -0.9 * p;  // positivity, as in the line sweeps
          p += v;
        }
      }
      for (std::size_t k : nodes) local_index[k] = 0;
    }
    // Residuals around the patches, each node once.
    for (std::size_t c : centres) {
      const long ci = static_cast<long>(c % nx), cj = static_cast<long>(c / nx);
      for (long j = std::max(0L, cj - 3); j <= std::min(static_cast<long>(ny) - 1, cj + 3); ++j)
        for (long i = std::max(0L, ci - 3); i <= std::min(static_cast<long>(nx) - 1, ci + 3); ++i) {
          const std::size_t k = static_cast<std::size_t>(i) + nx * static_cast<std::size_t>(j);
          if (op.fixed(k % nx, k / nx) || local_index[k] == -1) continue;
          double d[5];
          R[k] = op.node_residual(L.P, k % nx, k / nx, L.f, d);
          local_index[k] = -1;
        }
    }
    for (std::size_t c : centres) {
      const long ci = static_cast<long>(c % nx), cj = static_cast<long>(c / nx);
      for (long j = std::max(0L, cj - 3); j <= std::min(static_cast<long>(ny) - 1, cj + 3); ++j)
        for (long i = std::max(0L, ci - 3); i <= std::min(static_cast<long>(nx) - 1, ci + 3); ++i)
          local_index[static_cast<std::size_t>(i) + nx * static_cast<std::size_t>(j)] = 0;
    }
  }

  // One cycle on level l. On the finest level, if `stop_below` > 0 and the residual after pre-smoothing is already
  // below it (relative to `scale`), the cycle ends there: P then satisfies the tolerance. Returns that residual.
  double cycle(std::size_t l, double stop_below = 0.0, double scale = 1.0) {
    auto& L = levels_[l];
    if (l + 1 == levels_.size()) {  // coarsest: Newton with the direct solver
      const double r0 = std::max(L.op->residual_norm(L.P, L.f), 1e-300);
      newton_direct(*L.op, L.P, L.f, r0, 1e-10, 12);
      return 0.0;
    }
    smooth(l, opt_.pre_smooth + extra_smooth_, true);
    auto& R = L.R;
    L.op->residual(L.P, R, L.f, threads_);  // R = N(P) - f
    if (opt_.local_share > 0 && opt_.local_centres > 0 && opt_.local_steps > 0) local_relax(L, R);
    double rel = 0.0;
    if (l == 0) {  // the finest level's residual after pre-smoothing: the cycle's measure (and stop) point
      double s2 = 0;
      for (std::size_t j = 0; j < L.problem().grid.ny(); ++j)
        for (std::size_t i = 0; i < L.problem().grid.nx(); ++i)
          if (!L.op->fixed(i, j)) s2 += R[i + L.problem().grid.nx() * j] * R[i + L.problem().grid.nx() * j];
      rel = std::sqrt(s2) / scale;
      if (stop_below > 0 && rel <= stop_below) return rel;
    }
    inject(l);
    auto& C = levels_[l + 1];
    auto& Pc0 = L.Pc0;
    Pc0 = C.P;
    auto& Nc = L.Nc;
    C.op->residual(Pc0, Nc, {}, threads_);  // N_c(P_c0) (fixed rows: P - 1 = 0)
    const std::size_t nx = L.problem().grid.nx(), ny = L.problem().grid.ny(), Nx = C.problem().grid.nx();
    C.f.assign(Nc.size(), 0.0);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        if (L.op->fixed(i, j)) continue;
        const double r = -R[i + nx * j];
        for (auto [I, wx] : L.to_coarse.rx[i])
          for (auto [J, wy] : L.to_coarse.ry[j])
            if (wx > 0 && wy > 0) C.f[I + Nx * J] += wx * wy * r;
      }
    for (std::size_t J = 0; J < C.problem().grid.ny(); ++J)
      for (std::size_t I = 0; I < Nx; ++I) {
        const std::size_t k = I + Nx * J;
        C.f[k] = C.op->fixed(I, J) ? 0.0 : C.f[k] + Nc[k];
      }
    for (int g = 0; g < (l + 2 == levels_.size() ? 1 : opt_.cycle_index); ++g) cycle(l + 1);
    auto& e = L.e;
    e.resize(Pc0.size());
    for (std::size_t k = 0; k < e.size(); ++k) e[k] = C.P[k] - Pc0[k];
    prolong_add(l, e, false);
    smooth(l, opt_.post_smooth + extra_smooth_, false);
    return rel;
  }

  SolveReport run(std::vector<double>& P, bool cold, double scale) {
    core::check_interrupt();
    SolveReport rep;
    auto& F = levels_[0];
    F.f.clear();
    if (cold && opt_.full_multigrid && levels_.size() > 1) {
      // Full multigrid: solve the coarsest discretization, then interpolate and cycle level by level.
      for (auto& L : levels_) L.P.assign(L.problem().grid.nx() * L.problem().grid.ny(), 1.0), L.f.clear();
      auto& Cst = levels_.back();
      newton_direct(*Cst.op, Cst.P, {}, std::max(Cst.op->residual_norm(Cst.P), 1e-300), 1e-8, 30);
      for (std::size_t l = levels_.size() - 1; l-- > 0;) {
        prolong_add(l, levels_[l + 1].P, true);
        levels_[l].f.clear();
        cycle(l);
        if (l > 0) cycle(l);  // a second cycle on the coarser levels is cheap and starts the finest closer
      }
      P = F.P;
      rep.history.push_back(F.op->residual_norm(P, {}, threads_) / scale);  // after the FMG pass (one cycle)
      rep.iterations = 1;
    } else {
      F.P = P;
    }
    // Each cycle measures the residual after its pre-smoothing and stops there once below the tolerance, so the
    // residual is evaluated once per cycle (the history holds those values).
    // A warm start owed whole cycles is not measured first: nothing is decided on it (the chord iteration of the
    // steady solver asks for one cycle per attitude update and saves a residual evaluation each time).
    const bool measure_start = rep.history.empty() && rep.iterations >= opt_.min_iterations;
    double rel = measure_start ? F.op->residual_norm(F.P, {}, threads_) / scale
                               : (rep.history.empty() ? std::numeric_limits<double>::infinity() : rep.history.back());
    if (measure_start) rep.history.push_back(rel);
    rep.residual = rel;
    if (rel <= opt_.tolerance && rep.iterations >= opt_.min_iterations) rep.status = SolveReport::Status::Converged;
    std::size_t stall_base = 1;
    while (rep.status != SolveReport::Status::Converged) {
      core::check_interrupt();  // a requested stop (Ctrl-C) is taken between V-cycles
      if (rep.iterations >= opt_.max_iterations) {
        rel = F.op->residual_norm(F.P, {}, threads_) / scale;
        rep.history.push_back(rel);
        rep.residual = rel;
        rep.status = rel <= opt_.tolerance ? SolveReport::Status::Converged : SolveReport::Status::MaxIterations;
        break;
      }
      // The cycles owed to min_iterations run whole (their coarse correction is what they are for), and the
      // pressure such a cycle returns is measured: the history gets the cycle's measure point and then that.
      const bool whole = rep.iterations < opt_.min_iterations;
      rel = cycle(0, whole ? 0.0 : opt_.tolerance, scale);
      ++rep.iterations;
      if (whole && std::isfinite(rel)) {
        rep.history.push_back(rel);
        rel = F.op->residual_norm(F.P, {}, threads_) / scale;
      }
      rep.history.push_back(rel);
      rep.residual = rel;
      if (!std::isfinite(rel)) {
        rep.status = SolveReport::Status::Diverged;
        rep.message = "the residual is not finite";
        break;
      }
      if (rel <= opt_.tolerance) rep.status = SolveReport::Status::Converged;
      // A cycle (not the first after the FMG pass) that gains less than a factor 2 gets more smoothing from then on (up to 3 more sweeps each side):
      // on some fine grids one sweep is not enough and V(1,1) would stall where V(2,2) converges.
      const std::size_t hn = rep.history.size();
      if (!whole && hn >= 3 && rep.history[hn - 1] > 0.5 * rep.history[hn - 2] && extra_smooth_ < 3) {
        ++extra_smooth_;
        if (rep.message.empty()) rep.message = "smoothing raised";
        stall_base = hn;  // judge stagnation afresh with the stronger cycle
      }
      // Stagnation: less than a factor 2 gained over the last 6 cycles (or worse than the start).
      const std::size_t h = rep.history.size();
      if (rep.status != SolveReport::Status::Converged && h > stall_base + 6 &&
          (rep.history[h - 1] > 0.5 * rep.history[h - 7] || rep.history[h - 1] > 10 * rep.history.front())) {
        rep.status = SolveReport::Status::Diverged;
        rep.message = fmt::format("multigrid stalled at a relative residual of {:.2e}", rel);
        break;
      }
    }
    P = F.P;
    return rep;
  }

 private:
  SolverOptions opt_;
  int threads_ = 1;
  std::vector<Level> levels_;
  int extra_smooth_ = 0;  // sweeps added to pre_smooth and post_smooth after a weak cycle
};
}  // namespace

SolveReport solve_reynolds(const ReynoldsProblem& problem, std::vector<double>& P, const SolverOptions& options) {
  const auto t0 = Clock::now();
  std::unique_ptr<ReynoldsOperator> op;
  try {
    op = std::make_unique<ReynoldsOperator>(problem, ReynoldsOperator::Borrow{});  // the caller's problem, no copy
  } catch (const ConfigError& e) {
    SolveReport rep;
    rep.status = SolveReport::Status::Invalid;
    rep.message = e.what();
    return rep;
  }
  SolveReport rep = solve_reynolds(*op, P, options);
  rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();  // the operator's build included
  return rep;
}

std::vector<std::string> SolverOptions::validate() const {
  std::vector<std::string> p;
  auto count = [&](const char* name, int v, int lo, int hi) {
    if (v < lo || v > hi) p.push_back(fmt::format("{} = {}: must be in [{}, {}]", name, v, lo, hi));
  };
  if (!(tolerance > 0) || !std::isfinite(tolerance))
    p.push_back(fmt::format("tolerance = {:g}: must be finite and > 0", tolerance));
  count("max_iterations", max_iterations, 1, 100000);
  count("min_iterations", min_iterations, 0, 100000);
  count("pre_smooth", pre_smooth, 0, 100);
  count("post_smooth", post_smooth, 0, 100);
  if (pre_smooth + post_smooth < 1) p.push_back("pre_smooth + post_smooth = 0: a cycle must smooth at least once");
  count("max_levels", max_levels, 1, 64);
  count("cycle_index", cycle_index, 1, 2);  // W-cycles at most: higher indices cost cycle_index^levels
  count("coarsest_nodes", coarsest_nodes, 3, 1 << 20);
  if (!(local_share >= 0) || !std::isfinite(local_share))
    p.push_back(fmt::format("local_share = {:g}: must be finite and >= 0", local_share));
  count("local_centres", local_centres, 0, 1 << 20);
  count("local_steps", local_steps, 0, 100);
  count("threads", threads, 0, 1024);
  count("sweep_blocks", sweep_blocks, 1, 1 << 20);
  count("block_min_nodes", block_min_nodes, 0, 1 << 30);
  return p;
}

SolveReport solve_reynolds(const ReynoldsOperator& fine, std::vector<double>& P, const SolverOptions& options) {
  const auto t0 = Clock::now();
  SolveReport rep;
  if (auto problems = options.validate(); !problems.empty()) {
    rep.status = SolveReport::Status::Invalid;
    rep.message = "solver options: " + problems.front();
    return rep;
  }
  const ReynoldsProblem& problem = fine.problem();
  const std::size_t n = problem.grid.nx() * problem.grid.ny();
  bool cold = P.empty();
  if (cold) P.assign(n, 1.0);
  if (P.size() != n) {
    rep.status = SolveReport::Status::Invalid;
    rep.message = fmt::format("initial pressure has {} values, the grid {}", P.size(), n);
    return rep;
  }
  for (std::size_t k = 0; k < n; ++k)
    if (!(P[k] > 0) || !std::isfinite(P[k])) {
      rep.status = SolveReport::Status::Invalid;
      rep.message = fmt::format("initial pressure at node {} (i {}, j {}) is {:g}: must be finite and > 0 (P = p / pa)",
                                k, k % problem.grid.nx(), k / problem.grid.nx(), P[k]);
      return rep;
    }
  // The ambient sides hold P = 1 whatever the start says (the residual leaves them out, so a start with other
  // values there would converge to the answer of other boundary pressures).
  for (std::size_t j = 0; j < fine.ny(); ++j)
    for (std::size_t i = 0; i < fine.nx(); ++i)
      if (fine.fixed(i, j)) P[i + fine.nx() * j] = 1.0;
  if (!cold) {
    cold = true;
    for (double v : P)
      if (v != 1.0) cold = false;
  }
  try {
    std::vector<double> ones(n, 1.0);
    if (options.method == SolverOptions::Method::Direct) {
      const ReynoldsOperator& op = fine;
      double scale = op.residual_norm(ones);
      if (!(scale > 0)) scale = 1.0;
      rep = newton_direct(op, P, {}, scale, options.tolerance, options.max_iterations);
    } else {
      Multigrid mg(fine, options);
      double scale = mg.fine_op().residual_norm(ones, {}, solver_threads(options));
      if (!(scale > 0)) scale = 1.0;
      const std::vector<double> P0 = P;
      rep = mg.run(P, cold, scale);
      if (!rep.converged() && options.fallback_to_direct) {
        const std::string why = fmt::format("multigrid: {} after {} cycles (residual {:.2e}) {}", to_string(rep.status),
                                            rep.iterations, rep.residual, rep.message);
        P = P0;
        auto d = newton_direct(fine, P, {}, scale, options.tolerance, std::max(options.max_iterations, 30));
        d.message = why + "; then Newton + UMFPACK: " + (d.message.empty() ? to_string(d.status) : d.message);
        d.iterations += rep.iterations;
        rep = d;
      }
    }
  } catch (const ConfigError& e) {
    rep.status = SolveReport::Status::Invalid;
    rep.message = e.what();
  }
  rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return rep;
}

}  // namespace hdi::airbearing
