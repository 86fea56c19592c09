// The facade's hooks for callers that hold a case in memory and keep the fields (the Python module), and the VTK
// files for ParaView. (python/tests/test_vtk.py reads the same files with VTK's own reader.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hdi/core/error.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/fly_job.hpp"
#include "hdi/simulation/vtk_files.hpp"

#include "case_folder.hpp"
#include "temp_folder.hpp"

using namespace hdi::simulation;
namespace fs = std::filesystem;

namespace {
std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// RFC 4648 base64 decoding, written here independently of the writer's encoder.
std::string unbase64(const std::string& text) {
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char ch : text) {
    int v;
    if (ch >= 'A' && ch <= 'Z') v = ch - 'A';
    else if (ch >= 'a' && ch <= 'z') v = ch - 'a' + 26;
    else if (ch >= '0' && ch <= '9') v = ch - '0' + 52;
    else if (ch == '+') v = 62;
    else if (ch == '/') v = 63;
    else continue;  // '=' and white space
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xFF);
    }
  }
  return out;
}

// The values of the DataArray `name` of a .vtr: its UInt64 byte count, then the doubles.
std::vector<double> vtk_array(const std::string& file_text, const std::string& name) {
  // (plain string search: std::regex recurses per character and overflows the stack on a long base64 block)
  const auto at = file_text.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const auto begin = file_text.find('>', at) + 1, end = file_text.find("</DataArray>", begin);
  const std::string raw = unbase64(file_text.substr(begin, end - begin));
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, raw.data(), sizeof bytes);
  REQUIRE(raw.size() == sizeof bytes + bytes);
  std::vector<double> v(bytes / sizeof(double));
  std::memcpy(v.data(), raw.data() + sizeof bytes, bytes);
  return v;
}
}  // namespace

TEST_CASE("a case handed over in memory and changed there gives the numbers of the same case read from its file",
          "[simulation][fly][fields]") {
  // the independent route: the changed case written as run.dat and read by the job as usual
  const auto on_file = hdi::test::tfc3_case("mem_file", 33);
  FlyJobOptions a;
  a.folder = on_file.string();
  const auto from_file = run_fly_job(a);

  // in memory: tfc3 as shipped (193 x 193), changed to 33 x 33 before the job sees it
  const auto shipped = hdi::test::tfc3_case("mem_shipped", 193);
  CaseFile cf;
  cf.run = read_run_file((shipped / "run.dat").string());
  cf.rail_path = (shipped / "rail.dat").string();
  cf.run.nx = cf.run.ny = 33;
  FlyJobOptions b;
  b.folder = shipped.string();
  b.case_file = cf;
  b.output_dir = hdi::test::temp_folder("test_mem_out").string();
  const auto in_memory = run_fly_job(b);

  REQUIRE(from_file.cases.size() == 1);
  REQUIRE(in_memory.cases.size() == 1);
  const auto &x = from_file.cases[0], &y = in_memory.cases[0];
  REQUIRE(x.ok);
  CHECK(y.attitude.hm == x.attitude.hm);  // bit for bit: the same job on the same inputs
  CHECK(y.attitude.pitch == x.attitude.pitch);
  CHECK(y.attitude.roll == x.attitude.roll);
  CHECK(y.force == x.force);
  CHECK(y.grid_nx == 33);
}

TEST_CASE("a field changed in memory to a value out of range is refused naming it", "[simulation][fly][fields]") {
  const auto dir = hdi::test::tfc3_case("mem_bad", 33);
  CaseFile cf;
  cf.run = read_run_file((dir / "run.dat").string());
  cf.rail_path = (dir / "rail.dat").string();
  cf.run.f0 = -1.0;
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.case_file = cf;
  try {
    run_fly_job(opt);
    FAIL("a negative load was accepted");
  } catch (const hdi::InputError& e) {
    CHECK(std::string(e.what()).find("f0") != std::string::npos);
  }
}

TEST_CASE("the fields a fly job hands out are its pressure file's and integrate to its force",
          "[simulation][fly][fields]") {
  const auto dir = hdi::test::tfc3_case("fields", 65);
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.vtk = true;
  std::vector<FlyRunFields> got;
  opt.on_fields = [&](const FlyCaseResult&, const FlyRunFields& f) { got.push_back(f); };
  const auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  REQUIRE(got.size() == 1);
  const auto& f = got[0];
  const auto& c = res.cases[0];
  const std::size_t nx = f.x.size(), ny = f.y.size();
  REQUIRE(nx * ny == f.pressure.size());
  // press01.dat: (p - pa) / pa in E23.15, half a unit of its 15th digit
  const auto press = hdi::core::read_matrix_file((dir / "press01.dat").string(), nx, ny);
  REQUIRE(press.values().size() == f.pressure.size());
  for (std::size_t k = 0; k < f.pressure.size(); ++k) {
    const double v = press.values()[k];
    CHECK(std::abs(f.pressure[k] / f.ambient_pressure - 1.0 - v) <= 5e-15 * std::abs(v) + 1e-15);
  }
  // the gauge pressure over the node-centred control volumes (between the midpoints) is the air bearing force;
  // summed in another order than the solver's: round-off of a few thousand terms against the net force
  double force = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double dx = 0.5 * (f.x[std::min(i + 1, nx - 1)] - f.x[i > 0 ? i - 1 : 0]);
      const double dy = 0.5 * (f.y[std::min(j + 1, ny - 1)] - f.y[j > 0 ? j - 1 : 0]);
      force += (f.pressure[i + nx * j] - f.ambient_pressure) * dx * dy;
    }
  CHECK(force == Approx(c.force).epsilon(1e-11));
  // the node shear is the mean of a node's faces: at an interior node of row 5, (face i-1 + face i) / 2
  const auto sx = f.node_shear_x();
  const std::size_t i = nx / 2, j = 5;
  const auto face = [&](std::size_t a) { return f.couette_x[a + (nx - 1) * j] + f.poiseuille_x[a + (nx - 1) * j]; };
  CHECK(sx[i + nx * j] == Approx(0.5 * (face(i - 1) + face(i))).epsilon(1e-15));
  // fields01.vtr holds the same values, bit for bit, and fields.pvd lists it
  const std::string vtr = read_text(dir / "fields01.vtr");
  CHECK(vtk_array(vtr, "pressure_Pa") == f.pressure);
  CHECK(vtk_array(vtr, "spacing_m") == f.spacing);
  CHECK(vtk_array(vtr, "x_m") == f.x);
  CHECK(vtk_array(vtr, "TimeValue") == std::vector<double>{1.0});
  CHECK(read_text(dir / "fields.pvd").find("file=\"fields01.vtr\"") != std::string::npos);
}

TEST_CASE("a VTK field of the wrong size is refused naming it", "[simulation][vtk]") {
  const auto dir = hdi::test::temp_folder("test_vtk_size");
  const std::vector<double> x{0, 1, 2}, y{0, 1}, ok(6, 1.0), bad(5, 1.0);
  write_vtr((dir / "ok.vtr").string(), x, y, {{"a", &ok}}, std::nan(""));
  CHECK(vtk_array(read_text(dir / "ok.vtr"), "a") == ok);
  try {
    write_vtr((dir / "bad.vtr").string(), x, y, {{"a", &ok}, {"wrong", &bad}}, 0.0);
    FAIL("a field of 5 values on a 3 x 2 grid was written");
  } catch (const hdi::ConfigError& e) {
    CHECK(std::string(e.what()).find("wrong") != std::string::npos);
    CHECK(std::string(e.what()).find("3 x 2 = 6") != std::string::npos);
  }
}
