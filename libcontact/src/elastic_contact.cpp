// Quasi-static elastic contact of the 5.1 simulator (Bhargava & Bogy 2006): Love's rectangle influence
// coefficients on a reduced grid, tensile points removed iteratively; see elastic_contact.hpp.
#include "hdi/contact/elastic_contact.hpp"

#include <fmt/core.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "validation.hpp"

namespace hdi::contact {

namespace {
// Antiderivative of 1/sqrt(X^2 + Y^2) in X and Y (d2G/dXdY = 1/r).
double love_g(double x, double y) {
  double g = 0;
  if (x != 0) g += x * std::asinh(y / std::abs(x));
  if (y != 0) g += y * std::asinh(x / std::abs(y));
  return g;
}

struct Block {
  double x0, x1, y0, y1, area, h;
  std::size_t i0, i1, j0, j1;  // cell index ranges [i0, i1) x [j0, j1)
};
}  // namespace

std::vector<std::string> ElasticContactParams::validate() const {
  std::vector<std::string> p;
  if (!detail::positive(elastic_modulus))
    p.push_back(fmt::format("elastic_modulus = {}: must be finite and > 0 [Pa]", elastic_modulus));
  if (!(friction_coefficient >= 0.0 && std::isfinite(friction_coefficient)))
    p.push_back(fmt::format("friction_coefficient = {}: must be finite and >= 0", friction_coefficient));
  if (max_unknowns < 1) p.push_back("max_unknowns = 0: must be >= 1");
  if (max_iterations < 1) p.push_back(fmt::format("max_iterations = {}: must be >= 1", max_iterations));
  return p;
}

double rectangle_influence(double x, double y, double x1, double x2, double y1, double y2, double e_star) {
  double X1 = x1 - x, X2 = x2 - x, Y1 = y1 - y, Y2 = y2 - y;
  double integral = love_g(X2, Y2) - love_g(X1, Y2) - love_g(X2, Y1) + love_g(X1, Y1);
  return integral / (std::numbers::pi * e_star);
}

ElasticContact::ElasticContact(ElasticContactParams params) : params_(params) {
  detail::throw_if_invalid(params_.validate(), "ElasticContactParams");
}

ElasticContactResult ElasticContact::evaluate(const core::Grid2D& edges, const core::Field2D& clearance,
                                              const MomentPoint& point, std::array<double, 2> velocity) const {
  const std::size_t nx = clearance.nx(), ny = clearance.ny();
  if (edges.nx() != nx + 1 || edges.ny() != ny + 1)
    throw ConfigError(fmt::format("ElasticContact::evaluate: clearance is {} x {} cells but the edges give {} x {}; "
                                  "edges.x / edges.y must have one more node than cells",
                                  nx, ny, edges.nx() - 1, edges.ny() - 1));
  const auto& ex = edges.x.nodes();
  const auto& ey = edges.y.nodes();
  ElasticContactResult out;
  auto& res = out.contact;
  res.pressure.assign(nx * ny, 0.0);

  // bounding box of the interfering cells
  std::size_t i0 = nx, i1 = 0, j0 = ny, j1 = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      if (clearance(i, j) < 0) {
        i0 = std::min(i0, i);
        i1 = std::max(i1, i + 1);
        j0 = std::min(j0, j);
        j1 = std::max(j1, j + 1);
      }
  std::vector<double> area(nx * ny), cx(nx * ny), cy(nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      std::size_t k = i + nx * j;
      area[k] = (ex[i + 1] - ex[i]) * (ey[j + 1] - ey[j]);
      cx[k] = 0.5 * (ex[i] + ex[i + 1]);
      cy[k] = 0.5 * (ey[j] + ey[j + 1]);
    }
  ContactCells cells;
  cells.clearance = clearance.values();
  cells.area = area;
  cells.x = cx;
  cells.y = cy;
  cells.uniform_velocity = velocity;
  if (i0 >= i1) return out;  // no interference: no contact

  // reduced grid: k x k blocks of the bounding box, the interfering ones (mean clearance < 0) are the unknowns
  std::vector<Block> blocks;
  for (std::size_t kb = 1;; ++kb) {
    blocks.clear();
    for (std::size_t bj = j0; bj < j1; bj += kb)
      for (std::size_t bi = i0; bi < i1; bi += kb) {
        Block b{ex[bi], ex[std::min(bi + kb, i1)], ey[bj], ey[std::min(bj + kb, j1)], 0, 0,
                bi, std::min(bi + kb, i1), bj, std::min(bj + kb, j1)};
        double hsum = 0;
        for (std::size_t j = b.j0; j < b.j1; ++j)
          for (std::size_t i = b.i0; i < b.i1; ++i) hsum += clearance(i, j) * area[i + nx * j];
        b.area = (b.x1 - b.x0) * (b.y1 - b.y0);
        b.h = hsum / b.area;
        if (b.h < 0) blocks.push_back(b);
      }
    out.block_size = kb;
    if (blocks.size() <= params_.max_unknowns) break;
  }
  const auto n = static_cast<Eigen::Index>(blocks.size());
  out.unknowns = blocks.size();
  if (n == 0) return out;

  Eigen::MatrixXd c(n, n);
  Eigen::VectorXd h(n);
  double hscale = 0;
  for (Eigen::Index a = 0; a < n; ++a) {
    const auto& ba = blocks[static_cast<std::size_t>(a)];
    h(a) = ba.h;
    hscale = std::max(hscale, std::abs(ba.h));
    double xa = 0.5 * (ba.x0 + ba.x1), ya = 0.5 * (ba.y0 + ba.y1);
    for (Eigen::Index b = 0; b < n; ++b) {
      const auto& bb = blocks[static_cast<std::size_t>(b)];
      c(a, b) = rectangle_influence(xa, ya, bb.x0, bb.x1, bb.y0, bb.y1, params_.elastic_modulus);
    }
  }

  // active set: drop tensile points, re-add points that penetrate after deformation
  std::vector<char> active(static_cast<std::size_t>(n), 1);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  bool converged = false;
  int it = 0;
  while (it < params_.max_iterations) {
    ++it;
    std::vector<Eigen::Index> idx;
    for (Eigen::Index a = 0; a < n; ++a)
      if (active[static_cast<std::size_t>(a)]) idx.push_back(a);
    const auto m = static_cast<Eigen::Index>(idx.size());
    p.setZero();
    if (m > 0) {
      Eigen::MatrixXd caa(m, m);
      Eigen::VectorXd rhs(m);
      for (Eigen::Index r = 0; r < m; ++r) {
        rhs(r) = -h(idx[static_cast<std::size_t>(r)]);
        for (Eigen::Index q = 0; q < m; ++q) caa(r, q) = c(idx[static_cast<std::size_t>(r)], idx[static_cast<std::size_t>(q)]);
      }
      Eigen::VectorXd pa = caa.partialPivLu().solve(rhs);
      for (Eigen::Index r = 0; r < m; ++r) p(idx[static_cast<std::size_t>(r)]) = pa(r);
    }
    bool changed = false;
    for (Eigen::Index a = 0; a < n; ++a)
      if (active[static_cast<std::size_t>(a)] && p(a) < 0) {
        active[static_cast<std::size_t>(a)] = 0;
        changed = true;
      }
    if (changed) continue;
    Eigen::VectorXd gap = h + c * p;
    const double tol = 1e-10 * hscale;
    for (Eigen::Index a = 0; a < n; ++a)
      if (!active[static_cast<std::size_t>(a)] && gap(a) < -tol) {
        active[static_cast<std::size_t>(a)] = 1;
        changed = true;
      }
    if (!changed) {
      converged = true;
      break;
    }
  }
  res.iterations = it;

  double pmax = 0, real_area = 0;
  for (Eigen::Index a = 0; a < n; ++a) {
    double pa = std::max(0.0, p(a));  // a non-converged iterate may hold tensile values: never report them
    if (!(pa > 0)) continue;
    const auto& b = blocks[static_cast<std::size_t>(a)];
    pmax = std::max(pmax, pa);
    real_area += b.area;
    for (std::size_t j = b.j0; j < b.j1; ++j)
      for (std::size_t i = b.i0; i < b.i1; ++i) res.pressure[i + nx * j] = pa;
  }
  integrate_pressure(cells, point, params_.friction_coefficient, res);
  res.real_area = real_area;
  res.max_pressure = pmax;
  if (!converged) {
    res.status = ContactStatus::NotConverged;
    res.message = fmt::format("active-set iteration limit {} reached", params_.max_iterations);
  } else {
    res.status = res.active_cells > 0 ? ContactStatus::Contact : ContactStatus::NoContact;
  }
  return out;
}

}  // namespace hdi::contact
