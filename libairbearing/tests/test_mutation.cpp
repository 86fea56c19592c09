#include <catch2/catch.hpp>
#include <cmath>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"
#include "mutation.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;
using hdi::test::slurp;

TEST_CASE(
    "hundreds of corrupted rail.dat variants each parse to a usable geometry or are refused naming file and "
    "line",
    "[airbearing][rail][mutation]") {
  struct Source {
    std::string name;
    std::string text;
    RailReadOptions opt;
  };
  std::vector<Source> sources = {
      {"tfc3", slurp(hdi::test::tfc3_rail()), {}},
      {"manual", slurp(hdi::test::data("cmlair_manual_sample_rail.dat")), {}},
      {"quick300", slurp(hdi::test::data("quick300_sample_rail.dat")), {1.25e-3, 1.0e-3, 0.3e-3}}};
  std::uint32_t seed = 20261212;
  for (const auto& src : sources) {
    const std::string name = src.name + "-variant.dat";
    const auto tally = hdi::test::run_mutants(src.text, 250, seed++, name, [&](const std::string& variant) {
      auto f = parse_rail_file(name, variant, src.opt);
      // What parses must be a usable geometry.
      SurfaceModel s(f.geometry);
      auto m = s.cell_moments({0, f.geometry.length / 8, 0, f.geometry.width / 8});
      CHECK(std::isfinite(m.mean_g(1)));
      CHECK(f.geometry.length > 0);
      CHECK(f.geometry.width > 0);
    });
    INFO(src.name << ": parsed " << tally.parsed << ", refused " << tally.refused);
    CHECK(tally.refused > 0);
  }
}
