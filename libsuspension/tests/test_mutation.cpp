// Corrupted variants of the suspension readers' files (the FE model's coordinate and matrix files, the plain
// mode file, ABAQUS fmesh.inp and fmodes.ext): each parses to a usable model or is refused naming file and
// line or field (tests/mutation.hpp).
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <string>

#include "hdi/suspension/fe_suspension.hpp"
#include "hdi/suspension/modal_suspension.hpp"
#include "mutation.hpp"
#include "temp_folder.hpp"

using namespace hdi::suspension;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
// A 4-DOF model: two nodes with z and pitch, a spring chain (symmetric positive definite matrices).
FeModelData small_model() {
  FeModelData d;
  d.mass = Eigen::MatrixXd::Identity(4, 4) * 1e-6;
  d.mass(0, 1) = d.mass(1, 0) = 1e-7;
  d.stiffness.setZero(4, 4);
  for (int i = 0; i < 4; ++i) d.stiffness(i, i) = 2e3;
  for (int i = 0; i < 3; ++i) d.stiffness(i, i + 1) = d.stiffness(i + 1, i) = -1e3;
  d.coords = {{0, 0, 0}, {0, 0, 0}, {1e-3, 0, 0}, {1e-3, 0, 0}};
  d.dof_types = {3, 5, 3, 5};
  return d;
}
void check_model(const FeModelData& d) {
  const auto n = d.mass.rows();
  CHECK(n > 0);
  CHECK(d.mass.cols() == n);
  CHECK(d.stiffness.rows() == n);
  CHECK(d.stiffness.cols() == n);
  CHECK(static_cast<Eigen::Index>(d.dof_types.size()) == n);
  CHECK(static_cast<Eigen::Index>(d.coords.size()) == n);
  CHECK(d.mass.allFinite());
  CHECK(d.stiffness.allFinite());
  CHECK((d.mass - d.mass.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * d.mass.cwiseAbs().maxCoeff());
  for (int t : d.dof_types) CHECK((t >= 1 && t <= 6));
}
void check_modes(const std::vector<SuspensionMode>& modes) {
  CHECK_FALSE(modes.empty());
  for (const auto& m : modes) {
    CHECK(m.frequency > 0);
    CHECK(std::isfinite(m.frequency));
    for (double v : m.slider) CHECK(std::isfinite(v));
    CHECK(std::isfinite(m.tab));
  }
}
}  // namespace

TEST_CASE("corrupted FE coordinate and matrix files parse to a consistent model or name file and line",
          "[suspension][files][mutation]") {
  const fs::path dir = hdi::test::temp_folder("mutants_fe");
  const FeFileNames names = FeFileNames::fileproc();
  write_fe_model(dir.string(), small_model(), names);
  std::uint32_t seed = 4211;
  for (const std::string& file : {names.coords, names.mass, names.stiffness}) {
    const fs::path path = dir / file;
    const std::string original = slurp(path);
    const std::vector<std::string> model_files{path.string(), (dir / names.coords).string(),
                                               (dir / names.mass).string(), (dir / names.stiffness).string()};
    const auto tally = hdi::test::run_mutants(original, 150, seed++, model_files, [&](const std::string& v) {
      write(path, v);
      check_model(read_fe_model(dir.string(), names));
    });
    write(path, original);
    INFO(file << ": parsed " << tally.parsed << ", refused " << tally.refused);
    CHECK(tally.refused > 0);
  }
}

TEST_CASE("corrupted plain mode files parse to positive frequencies or name file and line",
          "[suspension][modal][files][mutation]") {
  const fs::path path = hdi::test::temp_folder("mutants_modes") / "modes.txt";
  std::vector<SuspensionMode> modes(3);
  for (int m = 0; m < 3; ++m) {
    modes[m].frequency = 1500.0 * (m + 1);
    modes[m].slider = {0.0, 0.1 * m, 10.0 + m, -2.0, 3.5 * m, 0.0};
    modes[m].tab = 1.0 + m;
  }
  write_modes_plain(path.string(), modes);
  const auto tally = hdi::test::run_mutants(slurp(path), 200, 4212, path.string(), [&](const std::string& v) {
    write(path, v);
    check_modes(read_modes_plain(path.string()));
  });
  CHECK(tally.refused > 0);
}

TEST_CASE("corrupted ABAQUS fmesh.inp and fmodes.ext parse to the slider node's modes or name file and line",
          "[suspension][modal][files][mutation]") {
  const fs::path dir = hdi::test::temp_folder("mutants_abaqus");
  const std::vector<AbaqusNode> nodes{{10, {0, 0, 0}}, {20, {1e-3, 0, 0}}, {30, {2e-3, 0, 0}}};
  const std::vector<double> freq{1500.0, 4200.0};
  std::vector<std::vector<std::array<double, 6>>> sh(2);
  for (int m = 0; m < 2; ++m)
    for (int k = 0; k < 3; ++k) sh[m].push_back({0, 0, (k + 1.0) * (m + 1.0), 0.1 * k, -0.2 * m, 0});
  const fs::path mesh = dir / "fmesh.inp", ext = dir / "fmodes.ext";
  write_abaqus_modes(mesh.string(), ext.string(), nodes, freq, sh);
  std::uint32_t seed = 4213;
  for (const fs::path& path : {mesh, ext}) {
    const std::string original = slurp(path);
    const std::vector<std::string> mode_files{path.string(), mesh.string(), ext.string()};
    const auto tally = hdi::test::run_mutants(original, 150, seed++, mode_files, [&](const std::string& v) {
      write(path, v);
      check_modes(read_abaqus_modes(mesh.string(), ext.string(), 20, 30));
    });
    write(path, original);
    INFO(path << ": parsed " << tally.parsed << ", refused " << tally.refused);
    CHECK(tally.refused > 0);
  }
}
