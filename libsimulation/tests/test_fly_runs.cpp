// Several runs per case: radii, rpms and altitudes, in the reference's order, each row physically sensible.
#include <catch2/catch.hpp>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "hdi/airbearing/gas.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/core/memory.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/fly_job.hpp"

#include "case_folder.hpp"

using namespace hdi::simulation;
namespace fs = std::filesystem;
using Catch::Detail::Approx;

namespace {
fs::path runs_case(const std::string& name, const RunFile& run) { return hdi::test::case_folder("runs_" + name, run); }
RunFile coarse_tfc3() {
  auto run = read_run_file(hdi::test::src("examples/tfc3/run.dat"));
  run.nx = run.ny = 65;
  run.istiff = 0;
  run.iadpt = 0;
  return run;
}
}  // namespace

TEST_CASE("altitude runs fly lower in thinner air", "[simulation][fly][runs]") {
  auto run = coarse_tfc3();
  run.altitudes = {0.0, 3000.0};
  auto dir = runs_case("altitude", run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 2);
  const auto& sea = res.cases[0];
  const auto& high = res.cases[1];
  INFO(sea.status << " / " << high.status);
  REQUIRE(sea.ok);
  REQUIRE(high.ok);
  CHECK(sea.altitude == 0.0);
  CHECK(high.altitude == 3000.0);
  // both carry the same load
  CHECK(sea.force == Approx(high.force).epsilon(2e-4));
  // lower ambient pressure and a longer mean free path (1976 standard atmosphere: 70.1 kPa at 3 km) lower the
  // bearing's stiffness per spacing, so the slider flies lower
  CHECK(high.attitude.hm < sea.attitude.hm);
  CHECK(high.min_fh < sea.min_fh);
  const auto atm = hdi::airbearing::standard_atmosphere(3000.0, 1.0);
  CHECK(atm.pressure == Approx(70121.0).epsilon(2e-3));
}

TEST_CASE("runs over radii and rpms come in the reference's order", "[simulation][fly][runs]") {
  auto run = coarse_tfc3();
  run.radii = {20e-3, 27e-3};
  run.skews_deg = {2.0, 5.5};
  run.rpms = {7200.0, 10000.0};
  auto dir = runs_case("order", run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 4);
  // radii vary fastest, then rpms (then altitudes)
  CHECK(res.cases[0].radius == Approx(20e-3));
  CHECK(res.cases[1].radius == Approx(27e-3));
  CHECK(res.cases[0].rpm == Approx(7200.0));
  CHECK(res.cases[2].rpm == Approx(10000.0));
  CHECK(res.cases[3].skew_deg == Approx(5.5));
  for (const auto& c : res.cases) {
    INFO(c.index << ": " << c.status);
    REQUIRE(c.ok);
    CHECK(c.force / 9.81e-3 == Approx(0.8).epsilon(2e-4));
  }
  // the rows differ: each run solved its own conditions (the suction of this slider grows with speed, so the
  // fly height need not rise with it; only that the runs are distinct is asserted here)
  CHECK(res.cases[0].attitude.hm != res.cases[1].attitude.hm);
  CHECK(res.cases[0].attitude.hm != res.cases[2].attitude.hm);
}

TEST_CASE("sensitivity runs: base then minus and plus load, each carrying its own load", "[simulation][fly][runs]") {
  auto run = coarse_tfc3();
  run.iadpt = 0;
  run.loadinc = 0.1e-3;  // 0.1 g
  auto dir = runs_case("sens", run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 3);
  const double want[3] = {0.8, 0.7, 0.9};  // minus first, as the reference runs them
  for (int k = 0; k < 3; ++k) {
    const auto& c = res.cases[static_cast<std::size_t>(k)];
    INFO(c.variant << ": " << c.status);
    REQUIRE(c.ok);
    CHECK(c.force / 9.81e-3 == Approx(want[k]).epsilon(2e-4));
  }
  CHECK(res.cases[0].variant == "base");
  CHECK(res.cases[1].variant.rfind("load -", 0) == 0);
  CHECK(res.cases[2].variant.rfind("load +", 0) == 0);
  // a heavier load pushes the slider closer to the disk
  CHECK(res.cases[2].attitude.hm < res.cases[0].attitude.hm);
  CHECK(res.cases[1].attitude.hm > res.cases[0].attitude.hm);
}

TEST_CASE("a crown sensitivity run flies as the slider with that crown; twist moves the roll both ways",
          "[simulation][fly][runs][sensitivity]") {
  auto run = coarse_tfc3();
  run.crowninc = 2e-9;
  run.twistinc = 2e-9;
  auto dir = runs_case("sens_geometry", run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 5);  // base, crown -/+, twist -/+ (run.dat order, minus first)
  for (const auto& c : res.cases) {
    INFO(c.variant << ": " << c.status);
    REQUIRE(c.ok);
    CHECK(c.force / 9.81e-3 == Approx(0.8).epsilon(2e-4));
  }
  CHECK(res.cases[2].variant.rfind("crown +", 0) == 0);
  CHECK(res.cases[4].variant.rfind("twist +", 0) == 0);
  // The same slider with its crown raised in rail.dat (15 -> 17 nm), flown as a base case: the other way to it.
  auto plain = coarse_tfc3();
  auto crowned = runs_case("sens_crowned", plain);
  {
    std::ifstream in(crowned / "rail.dat", std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("1.5000E-008      5.0000E-009");
    REQUIRE(at != std::string::npos);
    text.replace(at, 11, "1.7000E-008");
    std::ofstream(crowned / "rail.dat", std::ios::binary) << text;
  }
  FlyJobOptions copt;
  copt.folder = crowned.string();
  auto cres = run_fly_job(copt);
  REQUIRE(cres.cases.size() == 1);
  REQUIRE(cres.cases[0].ok);
  const auto& a = res.cases[2].attitude;
  const auto& b = cres.cases[0].attitude;
  CHECK(a.hm == Approx(b.hm).epsilon(1e-3));
  CHECK(a.pitch == Approx(b.pitch).epsilon(1e-3));
  CHECK(a.roll == Approx(b.roll).margin(0.05e-6).epsilon(0));
  // and it differs from the base by more than that tolerance: the crown did change
  CHECK(std::abs(a.hm - res.cases[0].attitude.hm) > 3e-3 * res.cases[0].attitude.hm);
  // A twist of either sign rolls the slider to opposite sides of the base roll.
  const double r0 = res.cases[0].attitude.roll;
  CHECK((res.cases[3].attitude.roll - r0) * (res.cases[4].attitude.roll - r0) < 0);
}

TEST_CASE("a TOML case and its run.dat give the same result", "[simulation][fly][runs]") {
  auto run = coarse_tfc3();
  auto dir = runs_case("toml", run);
  write_case_toml((dir / "case.toml").string(), run);
  FlyJobOptions a, b;
  a.folder = dir.string();
  a.output_dir = (dir / "from_dat").string();
  b.folder = (dir / "case.toml").string();  // the case file itself; its rail.dat is beside it
  b.output_dir = (dir / "from_toml").string();
  auto ra = run_fly_job(a);
  auto rb = run_fly_job(b);
  REQUIRE(ra.cases.size() == 1);
  REQUIRE(rb.cases.size() == 1);
  REQUIRE(ra.cases[0].ok);
  REQUIRE(rb.cases[0].ok);
  CHECK(rb.cases[0].attitude.hm == Approx(ra.cases[0].attitude.hm).epsilon(1e-12));
  CHECK(rb.cases[0].attitude.pitch == Approx(ra.cases[0].attitude.pitch).epsilon(1e-12));
  CHECK(fs::exists(dir / "from_toml" / "result.dat"));
}

TEST_CASE("an adaptive run writes its own grid files and the final grid is graded", "[simulation][fly][runs]") {
  auto run = coarse_tfc3();
  run.iadpt = 1;
  run.isave = 1;
  auto dir = runs_case("adapt", run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  REQUIRE(res.cases[0].ok);
  CHECK(res.cases[0].adapted);
  CHECK(fs::exists(dir / "x01.dat"));
  CHECK(fs::exists(dir / "y01.dat"));
  CHECK(fs::exists(dir / "press01.dat"));
  CHECK(fs::exists(dir / "press01.svg"));
  // x.dat holds the final grid: node spacings vary (run.dat Max/Min 100)
  const auto x = hdi::core::read_grid_file((dir / "x.dat").string(), 1.0);
  double smallest = 1e9, largest = 0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    smallest = std::min(smallest, x.spacing(i)), largest = std::max(largest, x.spacing(i));
  CHECK(largest > 5 * smallest);
  // the mass flow's grid, the cell centres of the adapted grid, for this run and as the last one's
  for (const char* f : {"xm01.dat", "xm.dat"}) {
    const auto xm = hdi::core::read_grid_file((dir / f).string(), 1.0);
    REQUIRE(xm.size() + 1 == x.size());
    for (std::size_t i = 0; i < xm.size(); ++i) CHECK(xm.nodes()[i] == Approx(0.5 * (x.nodes()[i] + x.nodes()[i + 1])));
  }
}

TEST_CASE("Sort Runs orders the radius/skew pairs: smaller absolute skews first, or outer radii first",
          "[simulation][fly][runs]") {
  auto run = coarse_tfc3();
  run.nx = run.ny = 49;
  run.radii = {20e-3, 27e-3, 24e-3};
  run.skews_deg = {-8.0, 5.5, 2.0};
  for (int sort : {0, 1, 2}) {
    run.sort = sort;
    auto dir = runs_case("sort" + std::to_string(sort), run);
    FlyJobOptions opt;
    opt.folder = dir.string();
    const auto res = run_fly_job(opt);
    REQUIRE(res.cases.size() == 3);
    std::vector<double> radii, skews;
    for (const auto& c : res.cases) {
      INFO(c.status);
      CHECK(c.ok);
      radii.push_back(c.radius * 1e3), skews.push_back(c.skew_deg);
    }
    INFO("sort " << sort);
    const std::vector<double> want_r = sort == 0   ? std::vector<double>{20, 27, 24}
                                       : sort == 1 ? std::vector<double>{24, 27, 20}
                                                   : std::vector<double>{27, 24, 20};
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(radii[k] == Approx(want_r[k]));
      // each radius keeps its own skew
      CHECK(skews[k] == (radii[k] < 21 ? -8.0 : radii[k] > 26 ? 5.5 : 2.0));
      CHECK(res.cases[k].index == static_cast<int>(k) + 1);
    }
  }
}

TEST_CASE("at a non-zero altitude the air parameters of run.dat are ignored, the drive temperature is not",
          "[simulation][fly][runs]") {
  auto run = coarse_tfc3();
  run.nx = run.ny = 49;
  run.altitudes = {0.0, 1000.0};
  run.has_use_standard_air = true, run.use_standard_air = 0;
  auto other = run;
  other.p0 = 0.9e5, other.mean_free_path = 80e-9, other.viscosity = 1.7e-5;
  auto hot = run;
  hot.has_additional = hot.has_humidity = true;
  hot.temperature = 70.0;
  std::vector<FlyJobResult> res;
  for (const auto& [name, r] : {std::pair{"air_a", run}, std::pair{"air_b", other}, std::pair{"air_hot", hot}}) {
    FlyJobOptions opt;
    opt.folder = runs_case(name, r).string();
    res.push_back(run_fly_job(opt));
    REQUIRE(res.back().cases.size() == 2);
    for (const auto& c : res.back().cases) {
      INFO(name << ": " << c.status);
      REQUIRE(c.ok);
    }
  }
  // at altitude 0 the file's air decides (different air, different attitude) ...
  CHECK(std::abs(res[0].cases[0].attitude.hm - res[1].cases[0].attitude.hm) > 0.05e-9);
  // ... at 1000 m it does not (the same attitude to the solver's tolerance), but the drive's temperature does
  CHECK(res[0].cases[1].attitude.hm == Approx(res[1].cases[1].attitude.hm).epsilon(1e-9));
  CHECK(res[0].cases[1].attitude.pitch == Approx(res[1].cases[1].attitude.pitch).epsilon(1e-9));
  // (70 C instead of 25 C: viscosity +20 %, mean free path +15 %; the two nearly cancel in this rarefied film, and
  // hm moves by about 0.2 %)
  CHECK(std::abs(res[2].cases[1].attitude.hm / res[0].cases[1].attitude.hm - 1) > 5e-4);
  // the temperature is only used at altitude (manual 3.3.3.1.4)
  CHECK(res[2].cases[0].attitude.hm == Approx(res[0].cases[0].attitude.hm).epsilon(1e-9));
}

namespace {
std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
std::size_t occurrences(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto k = text.find(part); k != std::string::npos; k = text.find(part, k + 1)) ++n;
  return n;
}
// Clears a pending interruption when a test ends, however it ends (a later test must not inherit it).
struct InterruptGuard {
  InterruptGuard() { hdi::core::clear_interrupt(); }
  ~InterruptGuard() { hdi::core::clear_interrupt(); }
};
std::size_t lines_starting(const std::string& text, const std::string& prefix) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < text.size();) {
    const auto e = text.find('\n', k);
    if (text.compare(k, prefix.size(), prefix) == 0) ++n;
    if (e == std::string::npos) break;
    k = e + 1;
  }
  return n;
}
}  // namespace

TEST_CASE("an interrupted job keeps its finished runs and says in its files where it stopped",
          "[simulation][fly][runs][interrupt]") {
  auto run = coarse_tfc3();
  run.radii = {20e-3, 24e-3, 27e-3};
  run.skews_deg = {2.0, 4.0, 5.5};
  auto dir = runs_case("interrupt", run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  std::vector<int> done;
  // Ctrl-C while run 2 is being solved, as the signal handler would request it
  const InterruptGuard guard;
  opt.on_run = [&](const FlyCaseResult& c, int runs) {
    done.push_back(c.index);
    CHECK(runs == 3);
    if (c.index == 1) hdi::core::request_interrupt(SIGINT);
  };
  hdi::core::clear_interrupt();
  std::string message;
  try {
    run_fly_job(opt);
  } catch (const hdi::core::Interrupted& e) {
    message = e.what();
    CHECK(e.exit_status() == 130);
  }
  hdi::core::clear_interrupt();
  INFO(message);
  REQUIRE(done == std::vector<int>{1});  // run 2 is not a failed row: it stopped, and run 3 never started
  CHECK(message.find("during run 2 of 3 (radius 24.000 mm, skew 4.000 deg") != std::string::npos);
  const auto dat = text_of(dir / "result.dat");
  INFO(dat);
  CHECK(occurrences(dat, "  converged\n") == 1);  // run 1's row; run 2 has none
  CHECK(occurrences(dat, " RADIUS NO.") == 1);  // run 1's block in the reference's layout
  CHECK(dat.find(" HDISIM: EACH RUN'S STATUS") != std::string::npos);  // the table after the blocks
  CHECK(dat.find(" HDISIM: EACH RUN'S STATUS") < dat.find("the job stopped"));
  CHECK(dat.find("the job stopped: interrupted (SIGINT) during run 2 of 3") != std::string::npos);
  CHECK(dat.find("run 1 is complete above; 2 run(s) not solved") != std::string::npos);
  const auto csv = text_of(dir / "result.csv");
  CHECK(lines_starting(csv, "run,") == 1);  // the header
  CHECK(lines_starting(csv, "1,") == 1);
  CHECK(lines_starting(csv, "2,") == 0);
  const auto json = nlohmann::json::parse(text_of(dir / "result.json"));
  CHECK(json.at("interrupted").get<std::string>().rfind("interrupted (SIGINT) during run 2 of 3", 0) == 0);
  REQUIRE(json.at("runs").size() == 1);
  CHECK(json.at("runs").at(0).at("run").get<int>() == 1);
}

TEST_CASE("a job interrupted before its first run says that no run was finished", "[simulation][fly][interrupt]") {
  auto run = coarse_tfc3();
  auto dir = runs_case("interrupt_first", run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  const InterruptGuard guard;
  hdi::core::request_interrupt(SIGTERM);
  bool interrupted = false;
  try {
    run_fly_job(opt);
  } catch (const hdi::core::Interrupted& e) {
    interrupted = true;
    CHECK(e.exit_status() == 128 + SIGTERM);
  }
  hdi::core::clear_interrupt();
  CHECK(interrupted);
  const auto dat = text_of(dir / "result.dat");
  INFO(dat);
  CHECK(dat.find("interrupted (SIGTERM) during run 1 of 1") != std::string::npos);
  CHECK(dat.find("no run was finished; 1 run(s) not solved") != std::string::npos);
}

TEST_CASE("a grid that cannot fit in memory is refused up front, naming run.dat and nx ny",
          "[simulation][fly][memory]") {
  auto run = coarse_tfc3();
  run.nx = run.ny = 100000;  // 1e10 nodes: about 7 TB
  auto dir = runs_case("huge_grid", run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  try {
    run_fly_job(opt);
    FAIL("a 100000 x 100000 grid was not refused");
  } catch (const hdi::InputError& e) {
    CHECK(e.field() == "nx ny");
    CHECK(e.file().find("run.dat") != std::string::npos);
    CHECK(e.problem().find("100000 x 100000 grid") != std::string::npos);
    CHECK(e.problem().find("GB of memory") != std::string::npos);
  }
  const auto dat = text_of(dir / "result.dat");
  CHECK(dat.find("failed: ") != std::string::npos);
}

TEST_CASE("a grid that needs gigabytes is announced before the job runs", "[simulation][fly][memory]") {
  const auto avail = hdi::core::available_memory();
  if (!avail || *avail < (std::uint64_t{3} << 30)) return;  // the grid would be refused here instead
  auto run = coarse_tfc3();
  run.nx = run.ny = 1301;  // 1.69e6 nodes: about 1.2 GB
  auto dir = runs_case("large_grid", run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  std::vector<std::string> told;
  opt.on_warning = [&](const std::string& w) { told.push_back(w); };
  // The warning comes before anything is built; a stop requested up front ends the job at its first poll, so the
  // 1301^2 grid is never solved (the stop also proves that the warning came first)
  const InterruptGuard guard;
  hdi::core::request_interrupt();
  CHECK_THROWS_AS(run_fly_job(opt), hdi::core::Interrupted);
  hdi::core::clear_interrupt();
  REQUIRE(told.size() == 1);
  CHECK(told[0].find("1301 x 1301 grid") != std::string::npos);
  CHECK(told[0].find("GB of memory") != std::string::npos);
}
