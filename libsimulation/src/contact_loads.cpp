#include "hdi/simulation/contact_loads.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "hdi/airbearing/bearing.hpp"
#include "hdi/core/error.hpp"

namespace hdi::simulation {
using airbearing::Attitude;

std::vector<std::string> ContactLoadParams::validate() const {
  std::vector<std::string> p;
  if (samples < 1 || samples > 8) p.push_back(fmt::format("samples = {}: must be in [1, 8]", samples));
  if (!(friction_arm >= 0) || !std::isfinite(friction_arm))
    p.push_back(fmt::format("friction_arm = {:g}: must be finite and >= 0 [m]", friction_arm));
  if (asperity)
    for (auto& s : asperity_params.validate()) p.push_back("asperity_params." + s);
  if (surface_forces)
    for (auto& s : surface_params.validate()) p.push_back("surface_params." + s);
  return p;
}

ContactLoadParams contact_load_params(const RunFile& run, const std::string& path, std::vector<std::string>& warnings) {
  ContactLoadParams c;
  auto positive = [&](const char* field, double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v))
      throw InputError(path, 0, field,
                       fmt::format("{} = {:g}: {} must be finite and > 0 when icmodel = {} (asperity contact); set "
                                   "icmodel to 0 to switch contact off",
                                   field, v, what, run.icmodel));
  };
  if (run.icmodel != 0) {
    if (run.icmodel != 1 && run.icmodel != 2)
      throw InputError(path, 0, "icmodel",
                       fmt::format("icmodel = {}: must be 0 (no contact), 1 (Greenwood-Williamson) or 2 (elastic "
                                   "plastic)",
                                   run.icmodel));
    positive("stdasp", run.stdasp, "the standard deviation of asperity heights [m]");
    positive("dnsasp", run.dnsasp, "the asperity density [1/m^2]");
    positive("rdsasp", run.rdsasp, "the asperity radius of curvature [m]");
    positive("eyoung", run.eyoung, "the elastic modulus [Pa]");
    positive("yldstr", run.yldstr, "the yield strength [Pa]");
    if (!(run.pratio > -1 && run.pratio < 0.5))
      throw InputError(path, 0, "pratio", fmt::format("pratio = {:g}: Poisson's ratio must be in (-1, 0.5)", run.pratio));
    if (!(run.frcoe >= 0) || !std::isfinite(run.frcoe))
      throw InputError(path, 0, "frcoe", fmt::format("frcoe = {:g}: the friction coefficient must be >= 0", run.frcoe));
    c.asperity = true;
    auto& a = c.asperity_params;
    a.model = run.icmodel == 1 ? contact::AsperityModel::GreenwoodWilliamson : contact::AsperityModel::ChangEtsionBogy;
    a.material.elastic_modulus = run.eyoung;
    a.material.poisson_ratio = run.pratio;
    a.material.yield_strength = run.yldstr;
    a.material.friction_coefficient = run.frcoe;
    a.zones = {contact::RoughnessZone{run.stdasp, run.dnsasp, run.rdsasp}};
    a.gating = contact::GlideGating::None;
  }
  if (run.use_imf != 0) {
    if (!(run.const_a > 0) || !std::isfinite(run.const_a))
      throw InputError(path, 0, "ConstantA",
                       fmt::format("ConstantA = {:g}: the Hamaker constant A must be finite and > 0 [J] when use_imf "
                                   "= 1; set use_imf to 0 to switch the intermolecular force off",
                                   run.const_a));
    if (!(run.const_b >= 0) || !std::isfinite(run.const_b))
      throw InputError(path, 0, "ConstantB",
                       fmt::format("ConstantB = {:g}: the constant B must be finite and >= 0 [J m^6]", run.const_b));
    if (!std::isfinite(run.elecpot))
      throw InputError(path, 0, "elecpot", fmt::format("elecpot = {:g}: must be finite [V]", run.elecpot));
    c.surface_forces = true;
    c.surface_params.intermolecular = true;
    c.surface_params.hamaker_a = run.const_a;
    c.surface_params.constant_b = run.const_b;
    c.surface_params.potential = run.elecpot;
    // With asperity contact the slider may reach the disk: the repulsive B term (evaluated at the 0.1 nm floor it
    // is +7e11 Pa for the default constants) would then swamp the asperity pressure. The asperity model carries the
    // repulsion instead: clearances below the zero of the intermolecular pressure are evaluated at the zero, so the
    // surface force is the attraction only (continuous, 0 at and below the zero).
    if (c.asperity)
      c.surface_params.min_clearance =
          std::max(c.surface_params.min_clearance, contact::intermolecular_zero(run.const_a, run.const_b));
  } else if (run.elecpot != 0.0) {
    warnings.push_back(fmt::format("elecpot = {:g} V is ignored: the electrostatic force is switched on with the "
                                   "intermolecular force (use_imf = 1)",
                                   run.elecpot));
  }
  return c;
}

namespace {
// Gauss-Legendre nodes on [-1, 1] and weights (summing to 2), by Newton on P_n.
void gauss_legendre(int n, std::vector<double>& t, std::vector<double>& w) {
  t.assign(static_cast<std::size_t>(n), 0.0);
  w.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    // recompute the derivative at the converged node
    double p0 = 1, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
      p0 = p1, p1 = p2;
    }
    dp = n * (x * p1 - p0) / (x * x - 1);
    t[static_cast<std::size_t>(i)] = x;
    w[static_cast<std::size_t>(i)] = 2.0 / ((1 - x * x) * dp * dp);
  }
}
}  // namespace

struct ContactLoads::Impl {
  ContactLoadParams params;
  core::Grid2D grid;
  double length = 0, width = 0;
  std::optional<contact::AsperityContact> asperity;
  std::optional<contact::SurfaceForces> surface;
  // Per sample (cell-major: all samples of cell k at [k m, (k + 1) m), m = n^2): position, weight, offset g.
  std::vector<double> sx, sy, sw, sg;
  std::vector<double> ux, uy;  // unit disk velocity per cell (friction direction)
  std::size_t per_cell = 1;
};

ContactLoads::ContactLoads(const airbearing::SurfaceModel& surface, const core::Grid2D& grid,
                           ContactLoadParams params)
    : impl_(std::make_unique<Impl>()) {
  auto problems = params.validate();
  if (!problems.empty()) {
    std::string msg = "ContactLoadParams:";
    for (auto& p : problems) msg += " " + p + ";";
    throw ConfigError(msg);
  }
  auto& m = *impl_;
  m.params = std::move(params);
  m.grid = grid;
  m.length = surface.geometry().length, m.width = surface.geometry().width;
  if (auto problem = airbearing::grid_coverage_problem(grid, m.length, m.width); !problem.empty())
    throw ConfigError("contact loads: " + problem);
  if (m.params.asperity) m.asperity.emplace(m.params.asperity_params);
  if (m.params.surface_forces) m.surface.emplace(m.params.surface_params);
  std::vector<double> t, w;
  gauss_legendre(m.params.samples, t, w);
  const std::size_t n = t.size(), nx = grid.nx(), ny = grid.ny();
  m.per_cell = n * n;
  const auto ex = grid.x.dual_edges(), ey = grid.y.dual_edges();
  const std::size_t total = nx * ny * m.per_cell;
  m.sx.resize(total), m.sy.resize(total), m.sw.resize(total), m.sg.resize(total);
  m.ux.assign(nx * ny, 1.0), m.uy.assign(nx * ny, 0.0);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::size_t k = i + nx * j;
      const double xc = 0.5 * (ex[i] + ex[i + 1]), yc = 0.5 * (ey[j] + ey[j + 1]);
      const double hx = 0.5 * (ex[i + 1] - ex[i]), hy = 0.5 * (ey[j + 1] - ey[j]);
      for (std::size_t b = 0; b < n; ++b)
        for (std::size_t a = 0; a < n; ++a) {
          const std::size_t s = k * m.per_cell + a + n * b;
          m.sx[s] = xc + hx * t[a], m.sy[s] = yc + hy * t[b];
          m.sw[s] = hx * hy * w[a] * w[b];
          m.sg[s] = surface.offset(m.sx[s], m.sy[s]);
        }
    }
}

void ContactLoads::set_disk_motion(const airbearing::DiskMotion& disk) {
  auto& m = *impl_;
  const auto ex = m.grid.x.dual_edges(), ey = m.grid.y.dual_edges();
  const std::size_t nx = m.grid.nx(), ny = m.grid.ny();
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const auto u = disk.velocity(0.5 * (ex[i] + ex[i + 1]), 0.5 * (ey[j] + ey[j + 1]));
      const double speed = std::hypot(u.x, u.y);
      m.ux[i + nx * j] = speed > 0 ? u.x / speed : 0.0, m.uy[i + nx * j] = speed > 0 ? u.y / speed : 0.0;
    }
}

ContactLoads::~ContactLoads() = default;
ContactLoads::ContactLoads(ContactLoads&&) noexcept = default;
ContactLoads& ContactLoads::operator=(ContactLoads&&) noexcept = default;

const ContactLoadParams& ContactLoads::params() const { return impl_->params; }

airbearing::ExtraLoadSettings ContactLoads::settings() const {
  airbearing::ExtraLoadSettings s;
  s.allows_contact = impl_->params.asperity;
  return s;
}

airbearing::ExtraLoadModel ContactLoads::model() const {
  return [this](const Attitude& att, const airbearing::SuspensionLoad& load) {
    return evaluate(att, load.x, load.y).loads;
  };
}

ContactEvaluation ContactLoads::evaluate(const Attitude& att, double xl, double yl, bool fields) const {
  airbearing::require_finite(att, "contact loads");
  if (!std::isfinite(xl) || !std::isfinite(yl))
    throw ConfigError(fmt::format("contact loads: the load point ({:g}, {:g}) m is not finite", xl, yl));
  const auto& m = *impl_;
  ContactEvaluation r;
  const std::size_t nx = m.grid.nx(), ny = m.grid.ny(), ncell = nx * ny, per = m.per_cell;
  if (fields) {
    r.contact_pressure = core::Field2D(nx, ny);
    r.imf_pressure = core::Field2D(nx, ny);
  }
  const double mu = m.params.asperity ? m.params.asperity_params.material.friction_coefficient : 0.0;
  const double L = m.length, hw = 0.5 * m.width;
  double min_h = std::numeric_limits<double>::infinity();
  double fc = 0, mcx = 0, mcy = 0, fi = 0, mix = 0, miy = 0, area = 0, ffx = 0, ffy = 0;
  for (std::size_t k = 0; k < ncell; ++k) {
    double cf = 0, cmx = 0, cmy = 0, ca = 0, sf = 0, smx = 0, smy = 0, cell_area = 0;
    for (std::size_t s = k * per; s < (k + 1) * per; ++s) {
      const double h = att.hm + att.pitch * (L - m.sx[s]) + att.roll * (hw - m.sy[s]) + m.sg[s];
      min_h = std::min(min_h, h);
      const double w = m.sw[s], dx = m.sx[s] - xl, dy = m.sy[s] - yl;
      cell_area += w;
      if (m.asperity) {
        const double p = m.asperity->pressure(h) * w;
        if (p != 0.0) {
          cf += p, cmx += p * dx, cmy += p * dy;
          ca += m.asperity->area_ratio(h) * w;
        }
      }
      if (m.surface) {
        const double p = m.surface->pressure(h) * w;
        sf += p, smx += p * dx, smy += p * dy;
      }
    }
    fc += cf, mcx += cmx, mcy += cmy, area += ca;
    fi += sf, mix += smx, miy += smy;
    if (cf != 0.0) {
      ++r.contact_cells;
      ffx += mu * cf * m.ux[k], ffy += mu * cf * m.uy[k];
      r.contact_p_max = std::max(r.contact_p_max, cf / cell_area);
    }
    if (fields) {
      r.contact_pressure.values()[k] = cf / cell_area;
      r.imf_pressure.values()[k] = sf / cell_area;
    }
  }
  // friction acts in the contact plane: its moment about a load point at height z0 (libcontact's convention,
  // mapped to the air bearing's moment_x = -M_y, moment_y = M_x)
  const double z0 = m.params.friction_arm;
  r.loads.contact_force = fc;
  r.loads.contact_moment_x = mcx + z0 * ffx;
  r.loads.contact_moment_y = mcy + z0 * ffy;
  r.loads.imf_force = fi, r.loads.imf_moment_x = mix, r.loads.imf_moment_y = miy;
  r.friction_x = ffx, r.friction_y = ffy;
  r.real_area = area;
  r.min_spacing = min_h;
  return r;
}

}  // namespace hdi::simulation
