#include "text_util.hpp"
#include "hdi/suspension/modal_suspension.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"

namespace hdi::suspension {
using core::TextReader;

std::vector<std::string> ModalSuspensionParams::validate() const {
  std::vector<std::string> e;
  if (modes.empty()) e.push_back("modes: at least one mode is needed (nmodes >= 1)");
  for (std::size_t i = 0; i < modes.size(); ++i)
    if (!(modes[i].frequency > 0) || !std::isfinite(modes[i].frequency))
      e.push_back(fmt::format("modes[{}].frequency = {} must be > 0 [Hz]", i, modes[i].frequency));
  for (const auto& s : damping.validate()) e.push_back("damping." + s);
  if (!(preload >= 0)) e.push_back(fmt::format("preload = {} must be >= 0 [N]", preload));
  for (const auto& s : newmark.validate()) e.push_back("newmark." + s);
  return e;
}

namespace {
using detail::numeric_line;
ModalSuspensionParams checked(ModalSuspensionParams p) {
  if (auto e = p.validate(); !e.empty()) {
    std::string s;
    for (const auto& x : e) s += (s.empty() ? "" : "; ") + x;
    throw ConfigError("ModalSuspensionParams: " + s);
  }
  return p;
}
Eigen::MatrixXd shapes(const ModalSuspensionParams& p) {
  Eigen::MatrixXd phi(7, static_cast<Eigen::Index>(p.modes.size()));
  for (std::size_t i = 0; i < p.modes.size(); ++i) {
    for (std::size_t k = 0; k < 6; ++k) phi(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) = p.modes[i].slider[k];
    phi(6, static_cast<Eigen::Index>(i)) = p.modes[i].tab;
  }
  return phi;
}
Eigen::MatrixXd modal_matrix(const ModalSuspensionParams& p, int which) {
  const auto n = static_cast<Eigen::Index>(p.modes.size());
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = 2.0 * std::numbers::pi * p.modes[static_cast<std::size_t>(i)].frequency;
    d(i) = which == 0 ? 1.0 : which == 1 ? p.damping.alpha + p.damping.beta * w * w : w * w;
  }
  return d.asDiagonal();
}
}  // namespace

ModalSuspension::ModalSuspension(ModalSuspensionParams params)
    : p_(checked(std::move(params))),
      phi_(shapes(p_)),
      integ_(modal_matrix(p_, 0), modal_matrix(p_, 1), modal_matrix(p_, 2), p_.newmark) {
  const auto n = static_cast<Eigen::Index>(p_.modes.size());
  set_state(Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n));
}

Eigen::VectorXd ModalSuspension::modal_force(const SliderLoads& loads) const {
  if (loads.base_acceleration != 0.0)
    throw ConfigError("ModalSuspension: a base acceleration is not modelled (the modes' participation factors "
                      "phi' M e_z are not part of the modal data); use the FE or spring-damper suspension");
  Eigen::VectorXd f(7);
  for (std::size_t k = 0; k < 6; ++k) f(static_cast<Eigen::Index>(k)) = loads.slider[k];
  f(idx(SliderDof::Z)) -= p_.preload;
  f(6) = loads.tab_force;
  return phi_.transpose() * f;
}

void ModalSuspension::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const SliderLoads& loads) {
  integ_.set_state(q, qdot, modal_force(loads));
}

StepReport ModalSuspension::step(const SliderLoads& loads, double dt) {
  integ_.step(modal_force(loads), dt);
  t_ += dt;
  return {};
}

SliderMotion ModalSuspension::motion() const {
  const Eigen::VectorXd u = phi_ * integ_.u(), v = phi_ * integ_.v(), a = phi_ * integ_.a();
  SliderMotion m;
  for (std::size_t k = 0; k < 6; ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    m.displacement[k] = u(i), m.velocity[k] = v(i), m.acceleration[k] = a(i);
  }
  m.displacement[idx(SliderDof::Pitch)] += p_.static_pitch;
  m.displacement[idx(SliderDof::Roll)] += p_.static_roll;
  m.tab_z = u(6), m.tab_vz = v(6);
  return m;
}

std::vector<SuspensionMode> modes_from_model(const ModalResult& modal, const std::array<int, 7>& dofs) {
  std::vector<SuspensionMode> out;
  for (Eigen::Index i = 0; i < modal.frequency.size(); ++i) {
    SuspensionMode m;
    m.frequency = modal.frequency(i);
    for (std::size_t k = 0; k < 6; ++k) m.slider[k] = dofs[k] >= 0 ? modal.shapes(dofs[k], i) : 0.0;
    m.tab = dofs[6] >= 0 ? modal.shapes(dofs[6], i) : 0.0;
    out.push_back(m);
  }
  return out;
}

namespace {
// Skips header text: consumes lines until a numeric one, returns its tokens (throws at end).
std::vector<std::string_view> first_data_line(TextReader& r, const std::string& what) {
  while (true) {
    if (r.at_end()) throw r.error(what, "no data found (only header text)");
    auto tok = TextReader::split(r.read_line(what));
    if (numeric_line(tok)) return tok;
  }
}
std::vector<double> reals(TextReader& r, const std::vector<std::string_view>& tok, std::size_t n,
                          const std::string& what) {
  if (tok.size() != n) throw r.error(what, fmt::format("expected {} numbers on the line, found {}", n, tok.size()));
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    if (!TextReader::parse_real(tok[i], v[i]) || !std::isfinite(v[i]))
      throw r.error(what, fmt::format("expected a real number, found '{}'", tok[i]));
  return v;
}
long as_count(TextReader& r, double v, const std::string& what, long min) {
  if (v != std::floor(v) || v < static_cast<double>(min) || v > 1e7)
    throw r.error(what, fmt::format("expected an integer >= {}, found {}", min, v));
  return static_cast<long>(v);
}
}  // namespace

std::vector<SuspensionMode> read_modes_plain(const std::string& path) {
  TextReader r = TextReader::from_file(path);
  const long n = as_count(r, reals(r, first_data_line(r, "nmodes"), 1, "nmodes")[0], "nmodes", 1);
  std::vector<SuspensionMode> out;
  for (long i = 0; i < n; ++i) {
    const std::string w = fmt::format("mode {}", i + 1);
    if (r.at_end()) throw r.error(w, fmt::format("expected {} mode lines, found {}", n, i));
    auto v = reals(r, r.read_tokens(w), 8, w + " (f ux uy uz rx ry rz tab)");
    SuspensionMode m;
    m.frequency = v[0];
    if (!(m.frequency > 0)) throw r.error(w + " frequency", fmt::format("expected > 0 Hz, found {}", m.frequency));
    for (std::size_t k = 0; k < 6; ++k) m.slider[k] = v[k + 1];
    m.tab = v[7];
    out.push_back(m);
  }
  if (!r.at_end()) throw r.error("end", fmt::format("more data after the {} modes announced", n));
  return out;
}

void write_modes_plain(const std::string& path, const std::vector<SuspensionMode>& modes) {
  std::ofstream out(path);
  if (!out) throw ConfigError(fmt::format("write_modes_plain: cannot write {}", path));
  out << "hdisim suspension modes (mass-normalized, SI): f[Hz] ux uy uz rx ry rz tab\n" << modes.size() << '\n';
  for (const auto& m : modes) {
    out << fmt::format("{:.17g}", m.frequency);
    for (double s : m.slider) out << fmt::format(" {:.17g}", s);
    out << fmt::format(" {:.17g}\n", m.tab);
  }
}

std::vector<AbaqusNode> read_abaqus_nodes(const std::string& path) {
  TextReader r = TextReader::from_file(path);
  std::vector<AbaqusNode> nodes;
  bool in_node = false;
  while (!r.at_end()) {
    std::string line(r.read_line("fmesh.inp"));
    std::size_t b = line.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    if (line.compare(b, 2, "**") == 0) continue;
    if (line[b] == '*') {
      std::string key;
      for (std::size_t i = b + 1; i < line.size() && (std::isalpha(static_cast<unsigned char>(line[i])) || line[i] == ' '); ++i)
        if (line[i] != ' ') key += static_cast<char>(std::toupper(static_cast<unsigned char>(line[i])));
      in_node = key == "NODE";
      continue;
    }
    if (!in_node) continue;
    auto tok = TextReader::split(line);
    if (tok.size() < 3 || tok.size() > 4)
      throw r.error("*NODE", fmt::format("expected 'id, x, y[, z]', found {} values", tok.size()));
    AbaqusNode n;
    if (!TextReader::parse_int(tok[0], n.id) || n.id <= 0)
      throw r.error("*NODE id", fmt::format("expected a positive node number, found '{}'", tok[0]));
    for (std::size_t k = 1; k < tok.size(); ++k)
      if (!TextReader::parse_real(tok[k], n.x[k - 1]))
        throw r.error("*NODE coordinate", fmt::format("expected a real number, found '{}'", tok[k]));
    nodes.push_back(n);
  }
  if (nodes.empty()) throw InputError(path, 0, "*NODE", "no *NODE block found");
  return nodes;
}

std::vector<SuspensionMode> read_abaqus_modes(const std::string& fmesh_path, const std::string& fmodes_path, long ncg,
                                              long tab_node, int nmodes) {
  const auto nodes = read_abaqus_nodes(fmesh_path);
  auto has = [&](long id) {
    for (const auto& n : nodes)
      if (n.id == id) return true;
    return false;
  };
  if (!has(ncg)) throw InputError(fmesh_path, 0, "ncg", fmt::format("slider centre node {} is not in *NODE", ncg));
  if (tab_node > 0 && !has(tab_node))
    throw InputError(fmesh_path, 0, "tab node", fmt::format("tab node {} is not in *NODE", tab_node));
  TextReader r = TextReader::from_file(fmodes_path);
  auto head = reals(r, first_data_line(r, "nmodes nnodes"), 2, "nmodes nnodes");
  const long nm = as_count(r, head[0], "nmodes", 1), nn = as_count(r, head[1], "nnodes", 1);
  if (nmodes > nm)
    throw r.error_at(0, "nmodes", fmt::format("{} modes requested, the file holds {}", nmodes, nm));
  const long use = nmodes <= 0 ? nm : nmodes;
  std::vector<SuspensionMode> out;
  for (long m = 0; m < use; ++m) {
    const std::string w = fmt::format("mode {}", m + 1);
    auto hv = reals(r, r.read_tokens(w), 3, w + " (mode frequency generalized_mass)");
    if (as_count(r, hv[0], w + " number", 1) != m + 1)
      throw r.error(w + " number", fmt::format("expected mode number {}, found {}", m + 1, hv[0]));
    if (!(hv[1] > 0)) throw r.error(w + " frequency", fmt::format("expected > 0 Hz, found {}", hv[1]));
    if (!(hv[2] > 0)) throw r.error(w + " generalized mass", fmt::format("expected > 0, found {}", hv[2]));
    SuspensionMode mode;
    mode.frequency = hv[1];
    const double s = 1.0 / std::sqrt(hv[2]);
    bool found_c = false, found_t = tab_node <= 0;
    for (long k = 0; k < nn; ++k) {
      const std::string wn = fmt::format("{} node line {}", w, k + 1);
      auto v = reals(r, r.read_tokens(wn), 7, wn + " (node u1 u2 u3 ur1 ur2 ur3)");
      const long id = as_count(r, v[0], wn + " node", 1);
      if (id == ncg) {
        for (std::size_t j = 0; j < 6; ++j) mode.slider[j] = s * v[j + 1];
        found_c = true;
      }
      if (id == tab_node) mode.tab = s * v[3], found_t = true;
    }
    if (!found_c || !found_t)
      throw r.error(w, fmt::format("node {} missing from the mode's shape", !found_c ? ncg : tab_node));
    out.push_back(mode);
  }
  return out;
}

void write_abaqus_modes(const std::string& fmesh_path, const std::string& fmodes_path,
                        const std::vector<AbaqusNode>& nodes, const std::vector<double>& frequencies,
                        const std::vector<std::vector<std::array<double, 6>>>& shapes) {
  if (shapes.size() != frequencies.size())
    throw ConfigError("write_abaqus_modes: one shape set per frequency is needed");
  {
    std::ofstream out(fmesh_path);
    if (!out) throw ConfigError(fmt::format("write_abaqus_modes: cannot write {}", fmesh_path));
    out << "*HEADING\nhdisim generated suspension\n*NODE\n";
    for (const auto& n : nodes) out << fmt::format("{}, {:.17g}, {:.17g}, {:.17g}\n", n.id, n.x[0], n.x[1], n.x[2]);
  }
  std::ofstream out(fmodes_path);
  if (!out) throw ConfigError(fmt::format("write_abaqus_modes: cannot write {}", fmodes_path));
  out << "hdisim modes: nmodes nnodes; per mode: mode f[Hz] generalized mass; node u1 u2 u3 ur1 ur2 ur3\n";
  out << frequencies.size() << ' ' << nodes.size() << '\n';
  for (std::size_t m = 0; m < frequencies.size(); ++m) {
    if (shapes[m].size() != nodes.size()) throw ConfigError("write_abaqus_modes: one shape per node is needed");
    out << fmt::format("{} {:.17g} 1\n", m + 1, frequencies[m]);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      out << nodes[k].id;
      for (double v : shapes[m][k]) out << fmt::format(" {:.17g}", v);
      out << '\n';
    }
  }
}

}  // namespace hdi::suspension
