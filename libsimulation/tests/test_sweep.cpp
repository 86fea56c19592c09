#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/sweep.hpp"
#include "temp_folder.hpp"

using namespace hdi::simulation;
namespace fs = std::filesystem;

namespace {
const std::string kBase = std::string(HDI_SOURCE_DIR) + "/examples/tfc3/case.toml";

// A sweep file in a scratch folder, its base tfc3's case.toml (absolute).
SweepPlan plan_of(const std::string& name, const std::string& body) {
  const auto dir = hdi::test::temp_folder("sweep_" + name);
  const std::string text = "[sweep]\nbase = \"" + kBase + "\"\n" + body;
  return parse_sweep((dir / "sweep.toml").string(), text);
}

std::vector<std::string> texts(const SweepPlan& p, std::size_t value) {
  std::vector<std::string> v;
  for (const auto& r : p.runs) v.push_back(r.values.at(value).text());
  return v;
}

// The number in a value text "<number> <unit>".
double number_of(const std::string& text) { return std::stod(text.substr(0, text.find(' '))); }

hdi::InputError input_error(const std::string& body) {
  try {
    plan_of("bad", body);
  } catch (const hdi::InputError& e) {
    return e;
  }
  FAIL("no InputError for: " << body);
  throw;
}
}  // namespace

TEST_CASE("The axes of a sweep multiply, the first varying slowest, and the keys of one axis are zipped",
          "[simulation][sweep]") {
  const auto p = plan_of("product", R"(
[[vary]]
radius = ["20 mm", "25 mm"]
skew = ["1 deg", "2 deg"]
[[vary]]
crown = ["10 nm", "20 nm", "30 nm"]
)");
  REQUIRE(p.runs.size() == 6);  // 2 zipped pairs x 3 crowns
  CHECK(p.keys == std::vector<std::string>{"radius", "skew", "crown"});
  CHECK(texts(p, 0) == std::vector<std::string>{"20 mm", "20 mm", "20 mm", "25 mm", "25 mm", "25 mm"});
  CHECK(texts(p, 1) == std::vector<std::string>{"1 deg", "1 deg", "1 deg", "2 deg", "2 deg", "2 deg"});
  CHECK(texts(p, 2) == std::vector<std::string>{"10 nm", "20 nm", "30 nm", "10 nm", "20 nm", "30 nm"});
  for (std::size_t i = 0; i < p.runs.size(); ++i) CHECK(p.runs[i].index == static_cast<int>(i) + 1);
}

TEST_CASE("A range by count holds both ends exactly, a range by step reaches its end, integers stay integers",
          "[simulation][sweep]") {
  const auto p = plan_of("ranges", R"(
[[vary]]
radius = { from = "15 mm", to = "31 mm", count = 5 }
[[vary]]
"grid.x.nodes" = { from = 33, to = 65, step = 16 }
[[vary]]
"load.pitch_torque" = { from = "0.1 uN*m", to = "0.3 uN*m", step = "0.1 uN*m" }
)");
  REQUIRE(p.runs.size() == 5 * 3 * 3);
  // (31 - 15) / 4 = 4 mm steps: exact in binary, so the texts are the decimal values themselves
  std::set<std::string> radii, nodes, torques;
  for (const auto& r : p.runs) radii.insert(r.values[0].text()), nodes.insert(r.values[1].toml), torques.insert(r.values[2].text());
  CHECK(radii == std::set<std::string>{"15 mm", "19 mm", "23 mm", "27 mm", "31 mm"});
  CHECK(nodes == std::set<std::string>{"33", "49", "65"});
  // 0.1 + 2 * 0.1 is 0.30000000000000004 in binary: the step range still ends at its 'to' (3 values)
  REQUIRE(torques.size() == 3);
  CHECK(number_of(*torques.rbegin()) == Approx(0.3).epsilon(1e-15));
}

TEST_CASE("Seeded samples repeat with their seed and follow the stated uniform and normal distributions",
          "[simulation][sweep]") {
  const std::string body = R"(
[[vary]]
samples = 4000
seed = 12345
crown = { distribution = "uniform", low = "20 nm", high = "30 nm" }
load = { distribution = "normal", mean = "2.5 g", std = "0.05 g" }
)";
  const auto a = plan_of("random_a", body), b = plan_of("random_b", body);
  REQUIRE(a.runs.size() == 4000);
  auto other = body;
  other.replace(other.find("12345"), 5, "54321");
  const auto c = plan_of("random_c", other);
  CHECK(texts(a, 0) == texts(b, 0));
  CHECK(texts(a, 1) == texts(b, 1));
  CHECK(texts(a, 0) != texts(c, 0));
  const double n = 4000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (const auto& r : a.runs) {
    const double u = number_of(r.values[0].text()), g = number_of(r.values[1].text());
    CHECK(u >= 20);
    CHECK(u < 30);
    su += u, su2 += u * u, sn += g, sn2 += g * g;
  }
  const double mu = su / n, vu = su2 / n - mu * mu, mn = sn / n, vn = sn2 / n - mn * mn;
  // 5 standard errors: uniform on [20, 30): mean 25, variance 100/12, sd of the mean sqrt(100/12/n) = 0.046,
  // sd of the sample variance sqrt((1/180 - 1/144) 10^4 / n) ~ 0.12 (fourth central moment 10^4/80)
  CHECK(std::abs(mu - 25) < 5 * std::sqrt(100.0 / 12 / n));
  CHECK(std::abs(vu - 100.0 / 12) < 5 * std::sqrt((1e4 / 80 - std::pow(100.0 / 12, 2)) / n));
  // normal: mean 2.5, sd 0.05; sd of the mean 0.05/sqrt(n), of the sample variance 0.05^2 sqrt(2/n)
  CHECK(std::abs(mn - 2.5) < 5 * 0.05 / std::sqrt(n));
  CHECK(std::abs(vn - 0.0025) < 5 * 0.0025 * std::sqrt(2 / n));
}

TEST_CASE("A bad sweep names the file, the line and the key", "[simulation][sweep]") {
  auto e = input_error("\n[[vary]]\n\"load.lod\" = [\"1 g\"]\n");
  CHECK(e.line() == 5);
  CHECK(e.field() == "load.lod");
  CHECK_THAT(e.problem(), Catch::Contains("not a key of the base case"));
  e = input_error("\n[[vary]]\nradius = [\"20 mm\", \"25 mm\"]\nskew = [\"1 deg\"]\n");
  CHECK(e.field() == "skew");
  CHECK(e.line() == 6);
  CHECK_THAT(e.problem(), Catch::Contains("zipped"));
  e = input_error("\n[[vary]]\nradius = { from = \"20 mm\", to = \"3 cm\", count = 3 }\n");
  CHECK(e.field() == "radius");
  CHECK_THAT(e.problem(), Catch::Contains("same unit"));
  e = input_error("\n[[vary]]\ncrown = { distribution = \"normal\", mean = \"1 nm\", std = \"1 nm\" }\n");
  CHECK_THAT(e.problem(), Catch::Contains("'samples' and 'seed'"));
  e = input_error("\n[set]\nradius = \"20 mm\"\n[[vary]]\nradius = [\"1 mm\"]\n");
  CHECK_THAT(e.problem(), Catch::Contains("also in [set]"));
  e = input_error("\n[sweep2]\n");
  CHECK(e.field() == "sweep2");
  CHECK_THROWS_AS(parse_sweep("s.toml", "[sweep]\nbase = \"/no/such/case.toml\"\n"), hdi::InputError);
}

TEST_CASE("A run's case takes the sweep's values: radius and skew exactly as written, the crown in its own rail",
          "[simulation][sweep]") {
  const auto p = plan_of("case", R"(
[set]
"grid.x.nodes" = 49
[[vary]]
radius = ["20 mm"]
skew = ["-3.25 deg"]
crown = ["25 nm"]
load = ["2.5 g"]
)");
  const SweepCase c = make_sweep_case(p, 1);
  const auto dir = hdi::test::temp_folder("sweep_case_files");
  std::ofstream(dir / "case.toml") << c.toml;
  std::ofstream(dir / "rail.dat") << c.rail_text;
  const CaseFile cf = read_case_toml((dir / "case.toml").string());
  const CaseFile base = read_case_toml(kBase);
  // decimal digits are shifted, not multiplied: "20 mm" is the double of 0.020 itself
  CHECK(cf.run.radii == std::vector<double>{0.020});
  CHECK(cf.run.skews_deg == std::vector<double>{-3.25});
  CHECK(cf.run.f0 == Approx(0.0025).epsilon(1e-15));  // gram-force in run.dat's kilogram-force, one rounding
  CHECK(cf.run.nx == 49);
  CHECK(cf.run.ny == base.run.ny);
  CHECK(cf.run.rpms == base.run.rpms);
  CHECK(cf.rail_path == (dir / "rail.dat").string());
  const auto rail = hdi::airbearing::read_rail_file(cf.rail_path);
  const auto base_rail = hdi::airbearing::read_rail_file(base.rail_path);
  CHECK(rail.geometry.crown == Approx(25e-9).epsilon(1e-15));
  CHECK(rail.geometry.camber == base_rail.geometry.camber);
  CHECK(rail.geometry.rails.size() == base_rail.geometry.rails.size());
}

TEST_CASE("A run that fails is a failed row with its message, a finished sweep reruns nothing, and a folder of "
          "another plan is refused",
          "[simulation][sweep]") {
  const std::string body = R"(
[set]
"grid.x.nodes" = 33
"grid.y.nodes" = 33
"solution.adaptive_grid" = false
"solution.save_pressure" = false
"solution.stiffness" = false
[[vary]]
load = ["2.5 g", "-1 g"]
)";
  const auto p = plan_of("fail", body);
  const auto out = hdi::test::temp_folder("sweep_fail_out");
  SweepRunOptions o;
  o.out = out.string();
  o.workers = 1;
  auto sum = run_sweep(p, o);
  CHECK(sum.ran == 2);
  CHECK(sum.failed == 1);
  const auto t = collect_sweep(p, o.out);
  REQUIRE(t.rows.size() == 2);
  CHECK(t.missing == 0);
  CHECK(t.rows[0].ok);
  CHECK(t.rows[0].cases.size() == 1);
  CHECK_FALSE(t.rows[1].ok);
  CHECK(t.rows[1].cases.empty());
  CHECK_THAT(t.rows[1].message, Catch::StartsWith("failed:") && Catch::Contains("load"));
  const std::string csv = t.csv(false);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);  // header + one line per run
  CHECK_THAT(csv, Catch::Contains("\n2,-1 g,failed,"));

  sum = run_sweep(p, o);
  CHECK(sum.ran == 0);
  CHECK(sum.skipped == 2);
  CHECK(t.warnings.empty());

  // a row of another build (as if an executor of another commit had run it): collect names that run
  const auto row_file = out / "runs" / "0002" / "row.json";
  std::string text;
  {
    std::ifstream f(row_file);
    text.assign(std::istreambuf_iterator<char>(f), {});
  }
  const std::string key = "\"commit\": \"";
  const auto at = text.find(key);
  REQUIRE(at != std::string::npos);
  const auto end = text.find('"', at + key.size());  // the value's closing quote
  text.replace(at + key.size(), end - at - key.size(), "0123456789ab");
  std::ofstream(row_file) << text;
  const auto mixed = collect_sweep(p, o.out);
  REQUIRE(mixed.warnings.size() == 1);
  CHECK_THAT(mixed.warnings[0], Catch::Contains("run(s) 2 ") && Catch::Contains("0123456789ab"));

  auto changed = body;
  changed.replace(changed.find("-1 g"), 4, "3 g");
  const auto q = plan_of("fail_changed", changed);
  CHECK_THROWS_AS(run_sweep(q, o), hdi::InputError);
  CHECK_THROWS_AS(collect_sweep(q, o.out), hdi::InputError);
}

TEST_CASE("Run folders keep the fly job's legacy files only when the sweep asks", "[simulation][sweep]") {
  for (const bool keep : {false, true}) {
    const auto p = plan_of(keep ? "keep" : "nokeep", std::string("keep_outputs = ") + (keep ? "true" : "false") + R"(
[set]
"grid.x.nodes" = 33
"grid.y.nodes" = 33
"solution.adaptive_grid" = false
"solution.save_pressure" = false
"solution.stiffness" = false
[[vary]]
radius = ["20 mm"]
)");
    const auto out = hdi::test::temp_folder(keep ? "sweep_keep_out" : "sweep_nokeep_out");
    SweepRunOptions o;
    o.out = out.string();
    run_sweep(p, o);
    const auto run = out / "runs" / "0001";
    CHECK(fs::exists(run / "row.json"));
    CHECK(fs::exists(run / "case.toml"));
    CHECK(fs::exists(run / "result.dat") == keep);
    CHECK(fs::exists(run / "x.dat") == keep);
    CHECK_FALSE(fs::exists(run / "fly"));
  }
}

TEST_CASE("A dynamic base case sweeps with its own keys, and the slider launched faster away from the disk ends higher",
          "[simulation][sweep]") {
  const auto dir = hdi::test::temp_folder("sweep_dynamic");
  const std::string text = "[sweep]\nbase = \"" + std::string(HDI_SOURCE_DIR) +
                           "/examples/tfc3-dynamic/dynamic.toml\"\n" + R"(
[set]
"grid.nx" = 33
"grid.ny" = 33
"grid.adaptive" = false
"time.end" = "2 us"
radius = "25 mm"
[[vary]]
"initial.vz" = ["0.5 mm/s", "2 mm/s"]
)";
  const auto p = parse_sweep((dir / "sweep.toml").string(), text);
  CHECK(p.dynamic);
  REQUIRE(p.runs.size() == 2);
  SweepRunOptions o;
  o.out = (dir / "out").string();
  o.workers = 1;
  CHECK(run_sweep(p, o).ran == 2);
  const auto t = collect_sweep(p, o.out);
  REQUIRE(t.rows.size() == 2);
  for (const auto& r : t.rows) {
    REQUIRE(r.ok);
    REQUIRE(r.cases.size() == 1);
    const auto& c = r.cases[0];
    CHECK(c.radius == 0.025);  // the alias radius is the dynamic case's disk.radius, "25 mm" exactly
    CHECK(c.time == Approx(2e-6).epsilon(1e-12));  // 20 steps of 0.1 us: rounding of the sum only
    CHECK(c.grid_nx == 33);
    CHECK(c.hm_min <= 6.8718e-9);  // the history starts at the case's initial hm
  }
  // both start at the same attitude; vz is + away from the disk (dynamic_case.hpp): the faster launch is higher
  // after 2 us (the film's stiffness takes longer than that to turn it round)
  CHECK(t.rows[1].cases[0].hm > t.rows[0].cases[0].hm);
}
