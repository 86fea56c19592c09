#include "text_util.hpp"
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "hdi/suspension/fe_suspension.hpp"

namespace hdi::suspension {
using core::TextReader;

namespace {
using detail::numeric_line;


std::string path_in(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

Eigen::MatrixXd read_matrix(const std::string& path, Eigen::Index n, const char* what) {
  TextReader r = TextReader::from_file(path);
  Eigen::MatrixXd a(n, n);
  Eigen::Index k = 0;
  bool data = false;
  while (!r.at_end()) {
    auto line = r.read_line(what);
    auto tok = TextReader::split(line);
    if (tok.empty()) continue;
    if (!data && !numeric_line(tok)) continue;  // header text
    data = true;
    for (auto t : tok) {
      const std::string field = fmt::format("{}({},{})", what, k / n + 1, k % n + 1);
      double v;
      if (k >= n * n) throw r.error(field, fmt::format("more than {} x {} = {} numbers (one per coords row "
                                                       "squared)", n, n, n * n));
      if (!TextReader::parse_real(t, v) || !std::isfinite(v))
        throw r.error(field, fmt::format("expected a real number, found '{}'", t));
      a(k / n, k % n) = v;
      ++k;
    }
  }
  if (k != n * n)
    throw r.error(what, fmt::format("expected {} x {} = {} numbers (n from the coords file), found {}", n, n, n * n, k));
  const double scale = a.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      if (std::abs(a(i, j) - a(j, i)) > 1e-6 * scale)
        throw InputError(path, 0, fmt::format("{}({},{})", what, i + 1, j + 1),
                         fmt::format("matrix not symmetric: {} vs {} at ({},{})", a(i, j), a(j, i), j + 1, i + 1));
  return 0.5 * (a + a.transpose());
}

}  // namespace

FeModelData read_fe_model(const std::string& dir, const FeFileNames& names) {
  FeModelData d;
  {
    TextReader r = TextReader::from_file(path_in(dir, names.coords));
    bool data = false;
    while (!r.at_end()) {
      auto line = r.read_line("coords");
      auto tok = TextReader::split(line);
      if (tok.empty()) continue;
      if (!data && !numeric_line(tok)) continue;
      data = true;
      const std::string row = fmt::format("coords row {}", d.coords.size() + 1);
      if (tok.size() != 4)
        throw r.error(row, fmt::format("expected 4 values 'x y z type', found {}", tok.size()));
      std::array<double, 3> x{};
      for (int j = 0; j < 3; ++j)
        if (!TextReader::parse_real(tok[static_cast<std::size_t>(j)], x[static_cast<std::size_t>(j)]))
          throw r.error(row + (j == 0 ? " x" : j == 1 ? " y" : " z"),
                        fmt::format("expected a real number, found '{}'", tok[static_cast<std::size_t>(j)]));
      double tv;
      if (!TextReader::parse_real(tok[3], tv) || tv != std::floor(tv) || tv < 1 || tv > 6)
        throw r.error(row + " type", fmt::format("expected a DOF type 1..6 (x, y, z, rotx, roty, rotz), found '{}'",
                                                 tok[3]));
      d.coords.push_back(x);
      d.dof_types.push_back(static_cast<int>(tv));
    }
    if (d.coords.empty()) throw r.error("coords", "no DOF rows found");
  }
  const auto n = static_cast<Eigen::Index>(d.coords.size());
  d.mass = read_matrix(path_in(dir, names.mass), n, "mass");
  d.stiffness = read_matrix(path_in(dir, names.stiffness), n, "stiffness");
  return d;
}

void write_fe_model(const std::string& dir, const FeModelData& d, const FeFileNames& names) {
  const auto n = static_cast<Eigen::Index>(d.coords.size());
  if (d.mass.rows() != n || d.mass.cols() != n || d.stiffness.rows() != n || d.stiffness.cols() != n ||
      static_cast<Eigen::Index>(d.dof_types.size()) != n)
    throw ConfigError(fmt::format("write_fe_model: matrices, coords and dof types must all have size {}", n));
  std::filesystem::create_directories(dir);
  auto open = [&](const std::string& name) {
    std::ofstream out(path_in(dir, name));
    if (!out) throw ConfigError(fmt::format("write_fe_model: cannot write {}", path_in(dir, name)));
    return out;
  };
  {
    auto out = open(names.coords);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& x = d.coords[static_cast<std::size_t>(i)];
      out << fmt::format("{:.17g} {:.17g} {:.17g} {}\n", x[0], x[1], x[2], d.dof_types[static_cast<std::size_t>(i)]);
    }
  }
  for (int w = 0; w < 2; ++w) {
    auto out = open(w == 0 ? names.mass : names.stiffness);
    const Eigen::MatrixXd& a = w == 0 ? d.mass : d.stiffness;
    for (Eigen::Index i = 0; i < n; ++i) {
      std::string line;
      for (Eigen::Index j = 0; j < n; ++j) line += fmt::format("{}{:.17g}", j ? " " : "", a(i, j));
      out << line << '\n';
    }
  }
}

}  // namespace hdi::suspension
