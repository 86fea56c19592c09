// The JSON files (through nlohmann-json) and the provenance of the jobs' results.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "case_folder.hpp"
#include "hdi/core/build_info.hpp"
#include "hdi/core/error.hpp"
#include "hdi/simulation/dynamic_job.hpp"
#include "hdi/simulation/fly_job.hpp"
#include "hdi/simulation/geometry_job.hpp"
#include "hdi/simulation/provenance.hpp"

using namespace hdi::simulation;
namespace fs = std::filesystem;
using hdi::test::src;
using nlohmann::json;

namespace {
json read_json(const fs::path& p) {
  std::ifstream in(p);
  REQUIRE(in);
  return json::parse(in);
}
std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
// The digest coreutils' sha256sum prints for a file: an implementation independent of ours.
std::string sha256sum(const fs::path& p) {
  const std::string cmd = "sha256sum '" + p.string() + "'";
  FILE* f = popen(cmd.c_str(), "r");
  REQUIRE(f != nullptr);
  char buf[65] = {};
  const std::size_t n = std::fread(buf, 1, 64, f);
  pclose(f);
  REQUIRE(n == 64);
  return std::string(buf, 64);
}
// The same double, bit for bit (== would also take -0.0 for 0.0).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
const ProvenanceInput* input(const Provenance& p, const std::string& role) {
  for (const auto& f : p.inputs)
    if (f.role == role) return &f;
  return nullptr;
}
FlyJobResult fixed_attitude_run(const fs::path& dir) {
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.force_fixed_attitude = true;
  opt.override_attitude = true;
  opt.attitude = {6.8718e-9, 117.281e-6, -2.175e-6};
  opt.solver.threads = 1;
  opt.command_line = {"hdi", "fly", dir.string(), "--fixed-attitude", "--threads", "1"};
  return run_fly_job(opt);
}
}  // namespace

TEST_CASE("result.json holds each number of a run as the very double the job computed", "[simulation][json][fly]") {
  const auto dir = hdi::test::tfc3_case("json_precision", 33);
  const auto res = fixed_attitude_run(dir);
  REQUIRE(res.cases.size() == 1);
  const auto& c = res.cases[0];
  REQUIRE(c.ok);
  const auto j = read_json(dir / "result.json");
  REQUIRE(j.at("runs").size() == 1);
  const auto& r = j.at("runs").at(0);
  // written as text and parsed back: every value is the same double, bit for bit (Grisu2 output, round trip guaranteed)
  const std::pair<const char*, double> values[] = {
      {"radius_m", c.radius},       {"skew_deg", c.skew_deg},       {"rpm", c.rpm},
      {"hm_m", c.attitude.hm},      {"pitch_rad", c.attitude.pitch}, {"roll_rad", c.attitude.roll},
      {"force_N", c.force},         {"force_pos_N", c.force_pos},   {"force_neg_N", c.force_neg},
      {"xc_m", c.xc},               {"yc_m", c.yc},                 {"pitch_torque_Nm", c.pitch_torque},
      {"roll_torque_Nm", c.roll_torque}, {"min_fh_m", c.min_fh},    {"drag_x_N", c.drag_x},
      {"drag_y_N", c.drag_y},       {"yaw_torque_Nm", c.yaw_torque}, {"xc_pos_m", c.xc_pos}};
  for (const auto& [key, v] : values) {
    INFO(key << ": written " << r.at(key).dump() << ", computed " << fmt::format("{:a}", v));
    CHECK(same_bits(r.at(key).get<double>(), v));
  }
  REQUIRE(r.at("poi_fh_m").size() == c.poi_fh.size());
  for (std::size_t k = 0; k < c.poi_fh.size(); ++k) CHECK(same_bits(r.at("poi_fh_m").at(k).get<double>(), c.poi_fh[k]));
  // a fixed-attitude run has no error estimate: null, as before
  CHECK(r.at("err_hm_m").is_null());
  CHECK(r.at("status").get<std::string>() == "converged");
  CHECK(r.at("ok").get<bool>());
}

TEST_CASE("provenance.json of a fly job names its inputs with their SHA-256, the command line, the models and the grid",
          "[simulation][provenance][fly]") {
  const auto dir = hdi::test::tfc3_case("provenance_fly", 33);
  const auto res = fixed_attitude_run(dir);
  REQUIRE(res.cases.at(0).ok);
  const auto p = read_provenance(dir / "provenance.json");
  CHECK(p.job == "fly");
  CHECK(p.version == hdi::core::program_version());
  CHECK(p.commit == hdi::core::program_commit());
  CHECK_FALSE(p.commit.empty());
  CHECK(p.command_line == std::vector<std::string>{"hdi", "fly", dir.string(), "--fixed-attitude", "--threads", "1"});
  const auto* run = input(p, "run");
  const auto* rail = input(p, "rail");
  REQUIRE(run != nullptr);
  REQUIRE(rail != nullptr);
  CHECK(run->sha256 == sha256sum(dir / "run.dat"));
  CHECK(rail->sha256 == sha256sum(dir / "rail.dat"));
  CHECK(rail->bytes == fs::file_size(dir / "rail.dat"));
  const auto model = [&](const std::string& k) {
    for (const auto& [name, v] : p.models)
      if (name == k) return v;
    return std::string("(missing)");
  };
  CHECK(model("drag") == "reference");  // a run.dat case: the reference's choices
  CHECK(model("solution") == "fixed attitude");
  CHECK(model("flow") == "fk");  // tfc3 run.dat: imodel 3, the Fukui-Kaneko flow factors
  CHECK(p.nx == 33);
  CHECK(p.ny == 33);
  CHECK(p.threads_requested == 1);
  CHECK(p.threads == 1);
  CHECK_FALSE(p.host.empty());
  REQUIRE(p.start_time.size() == 24);  // 2026-12-22T13:20:05.123Z
  CHECK(p.start_time <= p.end_time);
  CHECK(std::find(p.outputs.begin(), p.outputs.end(), "result.dat") != p.outputs.end());
  CHECK(std::find(p.outputs.begin(), p.outputs.end(), "press01.dat") != p.outputs.end());
  // result.json embeds the same record; result.dat names the commit on its first line and the inputs in its trailer
  const auto j = read_json(dir / "result.json");
  CHECK(j.at("provenance").at("inputs").at(1).at("sha256").get<std::string>() == rail->sha256);
  CHECK(j.at("provenance").at("end_time_utc").get<std::string>() == p.end_time);
  const auto dat = read_text(dir / "result.dat");
  CHECK(dat.substr(0, dat.find('\n')).find(std::string("COMMIT ") + hdi::core::program_commit()) != std::string::npos);
  CHECK(dat.find("sha256 " + run->sha256) != std::string::npos);
}

TEST_CASE("dynamic.json holds the final state bit for bit and provenance.json records the dynamic case",
          "[simulation][provenance][dynamic]") {
  const auto out = hdi::test::temp_folder("provenance_dynamic");
  DynamicJobOptions opt;
  opt.case_path = src("examples/tfc3-dynamic");
  opt.output_dir = out.string();
  opt.grid_nodes = 33;
  opt.end_time = 5e-7;  // 5 steps of the case's 0.1 us
  opt.threads = 1;
  opt.command_line = {"hdi", "dynamic", opt.case_path};
  const auto result = run_dynamic_job(opt);
  REQUIRE(result.ok());
  const auto j = read_json(out / "dynamic.json");
  const auto& f = j.at("final_state");
  CHECK(same_bits(f.at("time_s").get<double>(), result.final_state.time));
  CHECK(same_bits(f.at("hm_m").get<double>(), result.final_state.attitude.hm));
  CHECK(same_bits(f.at("pitch_rad").get<double>(), result.final_state.attitude.pitch));
  CHECK(same_bits(f.at("roll_rad").get<double>(), result.final_state.attitude.roll));
  CHECK(same_bits(f.at("force_N").get<double>(), result.final_state.loads.force));
  CHECK(j.at("steps_done").get<long>() == 5);
  CHECK(j.at("status").get<std::string>() == "completed");
  const auto p = read_provenance(out / "provenance.json");
  CHECK(p.job == "dynamic");
  CHECK(p.command_line == opt.command_line);
  const auto* def = input(p, "dynamics.def");
  REQUIRE(def != nullptr);
  CHECK(def->sha256 == sha256sum(src("examples/tfc3-dynamic/dynamics.def")));
  REQUIRE(input(p, "rail") != nullptr);
  CHECK(input(p, "rail")->sha256 == sha256sum(input(p, "rail")->path));
  CHECK(p.nx == 33);
  CHECK(std::find(p.outputs.begin(), p.outputs.end(), "fhhist.dat") != p.outputs.end());
  CHECK(j.at("provenance").at("job").get<std::string>() == "dynamic");
}

TEST_CASE("the geometry job writes provenance.json beside geom.dat", "[simulation][provenance][geometry]") {
  const auto out = hdi::test::temp_folder("provenance_geometry");
  GeometryJobOptions opt;
  opt.rail_path = src("examples/tfc3/rail.dat");
  opt.output_dir = out.string();
  opt.nx = opt.ny = 17;
  const auto res = run_geometry_job(opt);
  const auto p = read_provenance(out / "provenance.json");
  CHECK(p.job == "geometry");
  CHECK(p.command_line.empty());  // a library call
  REQUIRE(p.inputs.size() == 1);
  CHECK(p.inputs[0].sha256 == sha256sum(opt.rail_path));
  CHECK(p.outputs == std::vector<std::string>{"x.dat", "y.dat", "geom.dat", "rails.svg", "provenance.json"});
}

TEST_CASE("a provenance.json that is not one is refused naming the file and the line", "[simulation][provenance][errors]") {
  const auto dir = hdi::test::temp_folder("provenance_bad");
  {
    std::ofstream(dir / "provenance.json") << "{\n  \"program\": \"hdisim\",\n  \"version\": \n}\n";
  }
  try {
    read_provenance(dir / "provenance.json");
    FAIL("no error");
  } catch (const hdi::InputError& e) {
    CHECK(e.line() == 4);  // the closing brace where a value was expected
    CHECK(e.file() == (dir / "provenance.json").string());
  }
  {
    std::ofstream(dir / "provenance.json") << "{\"program\": \"hdisim\"}\n";
  }
  CHECK_THROWS_WITH(read_provenance(dir / "provenance.json"), Catch::Contains("version"));
}
