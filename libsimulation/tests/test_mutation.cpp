// Corrupted variants of the case readers' files (run.dat and the TOML case): each parses to a usable case or
// is refused naming file and line or key (tests/mutation.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <string>

#include "case_folder.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/run_file.hpp"
#include "hdi/simulation/shock_job.hpp"
#include "mutation.hpp"

using namespace hdi::simulation;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
// What a solver needs of a case that parsed: a grid, operating points and air that make sense.
void check_run(const RunFile& r) {
  CHECK(r.nx >= 2);
  CHECK(r.ny >= 2);
  CHECK_FALSE(r.radii.empty());
  CHECK(r.radii.size() == r.skews_deg.size());
  for (double x : r.radii) CHECK((std::isfinite(x) && x > 0));
  for (double x : r.rpms) CHECK((std::isfinite(x) && x > 0));
  CHECK((std::isfinite(r.p0) && r.p0 > 0));
  CHECK((std::isfinite(r.mean_free_path) && r.mean_free_path > 0));
  CHECK((std::isfinite(r.viscosity) && r.viscosity > 0));
  CHECK(std::isfinite(r.hm));
  CHECK(std::isfinite(r.f0));
}
}  // namespace

TEST_CASE("corrupted run.dat variants parse to a usable run or name file and line",
          "[simulation][run][mutation]") {
  const std::string name = "run-variant.dat";
  std::uint32_t seed = 5101;
  for (const std::string& source :
       {hdi::test::src("examples/tfc3/run.dat"),
        hdi::test::src("libsimulation/tests/data/cmlair_manual_sample_run.dat")}) {
    const auto tally = hdi::test::run_mutants(
        slurp(source), 250, seed++, name, [&](const std::string& v) { check_run(parse_run_file(name, v)); });
    INFO(source << ": parsed " << tally.parsed << ", refused " << tally.refused);
    CHECK(tally.refused > 0);
  }
}

TEST_CASE("corrupted TOML case variants parse to a usable case or name file and line or key",
          "[simulation][case][mutation]") {
  const std::string name = hdi::test::src("examples/tfc3/variant.toml");  // the rail resolves beside it
  const auto tally = hdi::test::run_mutants(slurp(hdi::test::src("examples/tfc3/case.toml")), 300, 5103, name,
                                            [&](const std::string& v) {
                                              const CaseFile c = parse_case_toml(name, v);
                                              check_run(c.run);
                                              CHECK_FALSE(c.rail_path.empty());
                                            });
  INFO("parsed " << tally.parsed << ", refused " << tally.refused);
  CHECK(tally.refused > 0);
}

TEST_CASE("corrupted DynLULS.def shock and disk sections parse to a usable shock and disk or name file and line",
          "[simulation][shock][mutation]") {
  const std::string name = hdi::test::src("examples/tfc3-shock/variant.def");
  const auto tally = hdi::test::run_mutants(
      slurp(hdi::test::src("examples/tfc3-shock/DynLULS.def")), 300, 5107, name, [&](const std::string& v) {
        const ShockSections s = parse_shock_sections(name, v);
        CHECK(s.shock.validate().empty());
        if (s.disk_model) CHECK(s.disk.validate().empty());
        CHECK(s.ramp_option == 0);
      });
  INFO("parsed " << tally.parsed << ", refused " << tally.refused);
  CHECK(tally.refused > 0);
}
