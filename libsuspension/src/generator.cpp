#include "hdi/suspension/generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "hdi/core/error.hpp"

namespace hdi::suspension {

Section Section::strip(double w, double t) {
  Section s;
  s.area = w * t;
  s.iy = w * t * t * t / 12.0;
  s.iz = t * w * w * w / 12.0;
  const double a = std::max(w, t), b = std::min(w, t);
  s.j = a * b * b * b / 3.0 * (1.0 - 0.63 * b / a);  // thin rectangle (Roark)
  return s;
}

Section Section::flanged(double w, double t, double h) {
  // Web of width w at z = 0 plus two flanges of height h (thickness t) at the edges, rising to +h.
  Section s;
  s.area = w * t + 2.0 * h * t;
  const double zc = (2.0 * h * t * 0.5 * h) / s.area;
  s.iy = w * t * t * t / 12.0 + w * t * zc * zc + 2.0 * (t * h * h * h / 12.0 + h * t * (0.5 * h - zc) * (0.5 * h - zc));
  s.iz = t * w * w * w / 12.0 + 2.0 * h * t * (0.5 * w) * (0.5 * w);
  s.j = (w + 2.0 * h) * t * t * t / 3.0;  // open thin-walled section
  return s;
}

int FrameModel::add_node(const std::array<double, 3>& x) {
  nodes_.push_back(x);
  clamped_.push_back(false);
  return static_cast<int>(nodes_.size()) - 1;
}

void FrameModel::add_beam(int n1, int n2, const Section& s, const Material& m) {
  if (n1 < 0 || n2 < 0 || n1 >= node_count() || n2 >= node_count() || n1 == n2)
    throw ConfigError(fmt::format("FrameModel::add_beam: bad nodes {} {}", n1, n2));
  if (!(s.area > 0 && s.iy > 0 && s.iz > 0 && s.j > 0))
    throw ConfigError("FrameModel::add_beam: section properties must be > 0");
  if (!(m.young > 0 && m.density > 0 && m.poisson > -1 && m.poisson < 0.5))
    throw ConfigError("FrameModel::add_beam: material needs young > 0, density > 0, poisson in (-1, 0.5)");
  beams_.push_back({n1, n2, s, m});
}

void FrameModel::add_lumped(int node, double mass, const std::array<double, 3>& inertia) {
  if (node < 0 || node >= node_count()) throw ConfigError(fmt::format("FrameModel::add_lumped: bad node {}", node));
  lumped_.push_back({node, {mass, inertia[0], inertia[1], inertia[2]}});
}

void FrameModel::clamp(int node) {
  if (node < 0 || node >= node_count()) throw ConfigError(fmt::format("FrameModel::clamp: bad node {}", node));
  clamped_[static_cast<std::size_t>(node)] = true;
}

int FrameModel::dof(int node, int type) const {
  if (clamped_[static_cast<std::size_t>(node)]) return -1;
  int k = 0;
  for (int i = 0; i < node; ++i)
    if (!clamped_[static_cast<std::size_t>(i)]) k += 6;
  return k + type - 1;
}

namespace {
using Mat12 = Eigen::Matrix<double, 12, 12>;

// Local stiffness and consistent mass of a 3-D Euler-Bernoulli frame element (Przemieniecki, Theory of
// Matrix Structural Analysis, 1968, eq. 5.116 and 11.42). Local DOFs per node: u, v, w, rx, ry, rz.
void local_matrices(double L, const Section& s, const Material& m, Mat12& k, Mat12& mm) {
  k.setZero();
  mm.setZero();
  const double E = m.young, G = m.young / (2.0 * (1.0 + m.poisson));
  auto put = [](Mat12& a, int i, int j, double v) { a(i, j) += v; if (i != j) a(j, i) += v; };
  // axial (0, 6) and torsion (3, 9)
  put(k, 0, 0, E * s.area / L), put(k, 6, 6, E * s.area / L), put(k, 0, 6, -E * s.area / L);
  put(k, 3, 3, G * s.j / L), put(k, 9, 9, G * s.j / L), put(k, 3, 9, -G * s.j / L);
  // bending in the local xy plane: v (1, 7), rz (5, 11), rz = dv/dx
  {
    const double a = E * s.iz / (L * L * L);
    put(k, 1, 1, 12 * a), put(k, 7, 7, 12 * a), put(k, 1, 7, -12 * a);
    put(k, 1, 5, 6 * L * a), put(k, 1, 11, 6 * L * a), put(k, 7, 5, -6 * L * a), put(k, 7, 11, -6 * L * a);
    put(k, 5, 5, 4 * L * L * a), put(k, 11, 11, 4 * L * L * a), put(k, 5, 11, 2 * L * L * a);
  }
  // bending in the local xz plane: w (2, 8), ry (4, 10), ry = -dw/dx
  {
    const double a = E * s.iy / (L * L * L);
    put(k, 2, 2, 12 * a), put(k, 8, 8, 12 * a), put(k, 2, 8, -12 * a);
    put(k, 2, 4, -6 * L * a), put(k, 2, 10, -6 * L * a), put(k, 8, 4, 6 * L * a), put(k, 8, 10, 6 * L * a);
    put(k, 4, 4, 4 * L * L * a), put(k, 10, 10, 4 * L * L * a), put(k, 4, 10, 2 * L * L * a);
  }
  const double rl = m.density * s.area * L;
  put(mm, 0, 0, rl / 3), put(mm, 6, 6, rl / 3), put(mm, 0, 6, rl / 6);
  const double rj = m.density * (s.iy + s.iz) * L;  // polar mass moment per element
  put(mm, 3, 3, rj / 3), put(mm, 9, 9, rj / 3), put(mm, 3, 9, rj / 6);
  const double b = rl / 420.0;
  put(mm, 1, 1, 156 * b), put(mm, 7, 7, 156 * b), put(mm, 1, 7, 54 * b);
  put(mm, 1, 5, 22 * L * b), put(mm, 1, 11, -13 * L * b), put(mm, 7, 5, 13 * L * b), put(mm, 7, 11, -22 * L * b);
  put(mm, 5, 5, 4 * L * L * b), put(mm, 11, 11, 4 * L * L * b), put(mm, 5, 11, -3 * L * L * b);
  put(mm, 2, 2, 156 * b), put(mm, 8, 8, 156 * b), put(mm, 2, 8, 54 * b);
  put(mm, 2, 4, -22 * L * b), put(mm, 2, 10, 13 * L * b), put(mm, 8, 4, -13 * L * b), put(mm, 8, 10, 22 * L * b);
  put(mm, 4, 4, 4 * L * L * b), put(mm, 10, 10, 4 * L * L * b), put(mm, 4, 10, -3 * L * L * b);
}
}  // namespace

FeModelData FrameModel::assemble() const {
  std::vector<int> base(nodes_.size(), -1);
  int n = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (!clamped_[i]) base[i] = n, n += 6;
  FeModelData d;
  d.mass = Eigen::MatrixXd::Zero(n, n);
  d.stiffness = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (!clamped_[i])
      for (int t = 1; t <= 6; ++t) d.coords.push_back(nodes_[i]), d.dof_types.push_back(t);
  for (const auto& b : beams_) {
    const Eigen::Vector3d p1(nodes_[static_cast<std::size_t>(b.n1)].data()), p2(nodes_[static_cast<std::size_t>(b.n2)].data());
    const double L = (p2 - p1).norm();
    if (!(L > 0)) throw ConfigError("FrameModel::assemble: zero-length beam");
    const Eigen::Vector3d ex = (p2 - p1) / L;
    Eigen::Vector3d ref = std::abs(ex.z()) > 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d ey = ref.cross(ex).normalized(), ez = ex.cross(ey);
    Eigen::Matrix3d r;
    r.row(0) = ex, r.row(1) = ey, r.row(2) = ez;
    Mat12 t = Mat12::Zero();
    for (int q = 0; q < 4; ++q) t.block<3, 3>(3 * q, 3 * q) = r;
    Mat12 kl, ml;
    local_matrices(L, b.s, b.m, kl, ml);
    const Mat12 kg = t.transpose() * kl * t, mg = t.transpose() * ml * t;
    const int nn[2] = {b.n1, b.n2};
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 2; ++c) {
        const int ba = base[static_cast<std::size_t>(nn[a])], bc = base[static_cast<std::size_t>(nn[c])];
        if (ba < 0 || bc < 0) continue;
        d.stiffness.block(ba, bc, 6, 6) += kg.block<6, 6>(6 * a, 6 * c);
        d.mass.block(ba, bc, 6, 6) += mg.block<6, 6>(6 * a, 6 * c);
      }
  }
  for (const auto& [node, v] : lumped_) {
    const int b0 = base[static_cast<std::size_t>(node)];
    if (b0 < 0) continue;
    for (int k = 0; k < 3; ++k) d.mass(b0 + k, b0 + k) += v[0];
    for (int k = 0; k < 3; ++k) d.mass(b0 + 3 + k, b0 + 3 + k) += v[static_cast<std::size_t>(k + 1)];
  }
  return d;
}

std::vector<std::string> ExampleSuspensionParams::validate() const {
  std::vector<std::string> e;
  auto pos = [&e](double v, const char* f) {
    if (!(v > 0) || !std::isfinite(v)) e.push_back(fmt::format("{} = {} must be > 0", f, v));
  };
  pos(steel.young, "steel.young"), pos(steel.density, "steel.density");
  pos(hinge_length, "hinge_length"), pos(hinge_width, "hinge_width"), pos(hinge_thickness, "hinge_thickness");
  pos(load_beam_length, "load_beam_length"), pos(load_beam_width, "load_beam_width");
  pos(load_beam_thickness, "load_beam_thickness"), pos(tab_length, "tab_length"), pos(tab_width, "tab_width");
  pos(flexure_thickness, "flexure_thickness"), pos(outrigger_width, "outrigger_width");
  pos(gimbal_half_width, "gimbal_half_width"), pos(weld_offset, "weld_offset");
  pos(outrigger_overhang, "outrigger_overhang"), pos(neck_length, "neck_length"), pos(neck_width, "neck_width");
  pos(slider_mass, "slider_mass"), pos(limiter_gap, "limiter_gap"), pos(contact_stiffness, "contact_stiffness");
  for (int i = 0; i < 3; ++i) pos(slider_inertia[static_cast<std::size_t>(i)], "slider_inertia");
  if (!(flange_height >= 0)) e.push_back(fmt::format("flange_height = {} must be >= 0", flange_height));
  if (!(dimple_preload >= 0)) e.push_back(fmt::format("dimple_preload = {} must be >= 0", dimple_preload));
  if (!(weld_offset < load_beam_length))
    e.push_back(fmt::format("weld_offset = {} must be < load_beam_length = {}", weld_offset, load_beam_length));
  if (!(neck_length < outrigger_overhang))
    e.push_back(fmt::format("neck_length = {} must be < outrigger_overhang = {}", neck_length, outrigger_overhang));
  if (!(outrigger_overhang < tab_length))
    e.push_back(fmt::format("outrigger_overhang = {} must be < tab_length = {}", outrigger_overhang, tab_length));
  if (elements_per_mm < 1) e.push_back(fmt::format("elements_per_mm = {} must be >= 1", elements_per_mm));
  if (!(damping_ratio >= 0 && damping_f1 > 0 && damping_f2 > damping_f1))
    e.push_back("damping_ratio >= 0 and 0 < damping_f1 < damping_f2 are required");
  return e;
}

namespace {
// Chain of beams from node a to a new end point, subdivided; returns the nodes (a first).
std::vector<int> chain(FrameModel& fm, int a, const std::array<double, 3>& to, double z, const Section& s,
                       const Material& m, int per_mm) {
  const auto from = fm.node(a);
  const double L = std::hypot(to[0] - from[0], to[1] - from[1]);
  const int ne = std::max(1, static_cast<int>(std::ceil(L * 1e3 * per_mm)));
  std::vector<int> out{a};
  for (int i = 1; i <= ne; ++i) {
    const double f = static_cast<double>(i) / ne;
    const int nnew = fm.add_node({from[0] + f * (to[0] - from[0]), from[1] + f * (to[1] - from[1]), z});
    fm.add_beam(out.back(), nnew, s, m);
    out.push_back(nnew);
  }
  return out;
}

// Static stiffness at DOF d of K (all other DOFs free): 1 / (K^-1)_dd.
double point_stiffness(const Eigen::MatrixXd& k, int d) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(k.rows());
  f(d) = 1.0;
  return 1.0 / Eigen::FullPivLU<Eigen::MatrixXd>(k).solve(f)(d);
}

Eigen::MatrixXd remove_dof(const Eigen::MatrixXd& a, int d) {
  const Eigen::Index n = a.rows();
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < n; ++i)
    if (i != d) keep.push_back(i);
  return a(keep, keep);
}
}  // namespace

GeneratedSuspension generate_example_suspension(const ExampleSuspensionParams& p) {
  if (auto e = p.validate(); !e.empty()) {
    std::string s;
    for (const auto& x : e) s += (s.empty() ? "" : "; ") + x;
    throw ConfigError("ExampleSuspensionParams: " + s);
  }
  FrameModel fm;
  const int per = p.elements_per_mm;
  const double zf = -p.dimple_height;  // flexure plane (coordinates only: elements act in plan view)
  const Section hinge = Section::strip(p.hinge_width, p.hinge_thickness);
  const Section lb = Section::flanged(p.load_beam_width, p.load_beam_thickness, p.flange_height);
  const Section tab = Section::strip(p.tab_width, p.load_beam_thickness);
  const Section lb_arm = Section::flanged(0.3e-3, p.load_beam_thickness, p.flange_height);
  const Section outr = Section::strip(p.outrigger_width, p.flexure_thickness);
  const Section cross = Section::strip(0.2e-3, p.flexure_thickness);
  const Section neck = Section::strip(p.neck_width, p.flexure_thickness);
  const Section pad = Section::strip(0.8e-3, 0.2e-3);  // flexure tongue bonded to the slider: rigid
  const Material& m = p.steel;
  const double xh = p.hinge_length, xs = xh + p.load_beam_length, xw = xs - p.weld_offset,
               xe = xs + p.outrigger_overhang, xt = xs + p.tab_length, b = p.gimbal_half_width;
  // Mount, hinge and load beam along y = 0.
  const int mount = fm.add_node({0, 0, 0});
  fm.clamp(mount);
  auto h = chain(fm, mount, {xh, 0, 0}, 0, hinge, m, per);
  auto l1 = chain(fm, h.back(), {xw, 0, 0}, 0, lb, m, per);
  const int weld = l1.back();
  auto l2 = chain(fm, weld, {xs, 0, 0}, 0, lb, m, per);
  const int lb_dimple = l2.back();
  auto l3 = chain(fm, lb_dimple, {xe, 0, 0}, 0, lb, m, per);
  const int lb_e = l3.back();
  auto l4 = chain(fm, lb_e, {xt, 0, 0}, 0, tab, m, per);
  const int tab_node = l4.back();
  // Load beam lips for the limiters.
  const int lip_l = chain(fm, lb_e, {xe, -b, 0}, 0, lb_arm, m, 1).back();
  const int lip_r = chain(fm, lb_e, {xe, b, 0}, 0, lb_arm, m, 1).back();
  // Flexure: welded at `weld`, arms to the outriggers, outriggers to the cross piece, neck back to the pad.
  const Section weld_arm = Section::strip(0.4e-3, p.flexure_thickness);
  const int wl = chain(fm, weld, {xw, -b, zf}, zf, weld_arm, m, 2).back();
  const int wr = chain(fm, weld, {xw, b, zf}, zf, weld_arm, m, 2).back();
  const int el = chain(fm, wl, {xe, -b, zf}, zf, outr, m, per).back();
  const int er = chain(fm, wr, {xe, b, zf}, zf, outr, m, per).back();
  const int ce = chain(fm, el, {xe, 0, zf}, zf, cross, m, 2).back();
  fm.add_beam(ce, er, cross, m);
  auto nk = chain(fm, ce, {xe - p.neck_length, 0, zf}, zf, neck, m, 2);
  auto pd = chain(fm, nk.back(), {xs, 0, zf}, zf, pad, m, per);
  const int slider = pd.back();
  fm.add_lumped(slider, p.slider_mass, p.slider_inertia);

  GeneratedSuspension g;
  g.full = fm.assemble();
  // Masters: z of every node (keeps the bending and torsion dynamics), plus the slider's other five DOFs.
  for (int i = 0; i < fm.node_count(); ++i) {
    if (i == slider) {
      for (int t = 1; t <= 6; ++t) g.masters.push_back(fm.dof(i, t));
    } else if (fm.dof(i, 3) >= 0) {
      g.masters.push_back(fm.dof(i, 3));
    }
  }
  const GuyanResult red = guyan_reduce(g.full.mass, g.full.stiffness, g.masters);
  auto rdof = [&](int node, int type) {
    const int d = fm.dof(node, type);
    const auto it = std::find(g.masters.begin(), g.masters.end(), d);
    return static_cast<int>(it - g.masters.begin());
  };
  FeSuspensionParams& r = g.reduced;
  r.mass = red.mass;
  r.stiffness = red.stiffness;
  for (int d : g.masters) {
    r.coords.push_back(g.full.coords[static_cast<std::size_t>(d)]);
    r.dof_types.push_back(g.full.dof_types[static_cast<std::size_t>(d)]);
  }
  for (int t = 1; t <= 6; ++t) r.slider_dofs[static_cast<std::size_t>(t - 1)] = rdof(slider, t);
  r.tab_dof = rdof(tab_node, 3);
  ContactElementParams dimple{"dimple", rdof(lb_dimple, 3), rdof(slider, 3), 0.0, p.dimple_preload,
                              p.dimple_preload > 0, p.contact_stiffness};
  ContactElementParams lim1{"limiter 1", rdof(el, 3), rdof(lip_l, 3), p.limiter_gap, 0.0, false, p.contact_stiffness};
  ContactElementParams lim2{"limiter 2", rdof(er, 3), rdof(lip_r, 3), p.limiter_gap, 0.0, false, p.contact_stiffness};
  r.contacts = {dimple, lim1, lim2};
  r.damping = rayleigh_from_ratios(p.damping_ratio, p.damping_f1, p.damping_ratio, p.damping_f2);
  FeSuspension model(r);  // validates
  const std::vector<bool> closed{true, false, false}, open{false, false, false};
  const Eigen::MatrixXd kc = model.stiffness_with(closed);
  g.vertical_stiffness = point_stiffness(kc, r.slider_dofs[2]);
  g.roll_stiffness = point_stiffness(kc, r.slider_dofs[3]);
  g.pitch_stiffness = point_stiffness(kc, r.slider_dofs[4]);
  {
    const Eigen::MatrixXd ko = remove_dof(model.stiffness_with(open), r.tab_dof);
    const int sz = r.slider_dofs[2] > r.tab_dof ? r.slider_dofs[2] - 1 : r.slider_dofs[2];
    g.flexure_stiffness = point_stiffness(ko, sz);
  }
  g.free_frequencies = modal_analysis(r.mass, kc, 6).frequency;
  g.pinned_frequencies =
      modal_analysis(remove_dof(r.mass, r.slider_dofs[2]), remove_dof(kc, r.slider_dofs[2]), 6).frequency;
  return g;
}

void write_example_suspension(const GeneratedSuspension& g, const std::string& dir) {
  const FeSuspensionParams& r = g.reduced;
  FeModelData d{r.mass, r.stiffness, r.coords, r.dof_types};
  write_fe_model(dir, d, FeFileNames::fileproc());
  write_fe_model(dir, d, FeFileNames::cmlair());
  {
    std::ofstream out((std::filesystem::path(dir) / "dof_map.txt").string());
    if (!out) throw ConfigError(fmt::format("write_example_suspension: cannot write into {}", dir));
    out << "suspsz\n" << r.mass.rows() << "\n";
    out << "dofux dofuy dofuz dofrotx dofroty dofrotz doftab\n";
    for (int k : r.slider_dofs) out << k + 1 << ' ';
    out << r.tab_dof + 1 << "\n";
    out << "dtfac nocele\n" << r.step_reduction << ' ' << r.contacts.size() << "\n";
    out << "dofcu dofcd constat preload(mN) gap(m) stiffness(N/m)\n";
    for (const auto& c : r.contacts)
      out << fmt::format("{} {} {} {:.17g} {:.17g} {:.17g}\n", c.upper_dof + 1, c.lower_dof + 1,
                         c.initially_closed ? 1 : 0, c.preload * 1e3, c.gap, c.stiffness);
    out << fmt::format("alpha(1/s) beta(s)\n{:.17g} {:.17g}\n", r.damping.alpha, r.damping.beta);
  }
  FeSuspension model(r);
  const ModalResult modes = modal_analysis(r.mass, model.stiffness_with({true, false, false}), 10);
  std::array<int, 7> dofs{};
  for (std::size_t k = 0; k < 6; ++k) dofs[k] = r.slider_dofs[k];
  dofs[6] = r.tab_dof;
  write_modes_plain((std::filesystem::path(dir) / "modes.txt").string(), modes_from_model(modes, dofs));
}

}  // namespace hdi::suspension
