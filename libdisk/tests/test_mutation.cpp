// Corrupted variants of the disk readers' files (a#.dat / w#.dat, wave.def in both layouts, the shock table):
// each parses to a usable profile or is refused naming file and line or field (tests/mutation.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <string>

#include "hdi/disk/profile_files.hpp"
#include "hdi/disk/shock.hpp"
#include "mutation.hpp"
#include "temp_folder.hpp"
#include "test_util.hpp"

using namespace hdi::disk;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
bool increasing(const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1])) return false;
  return true;
}
bool finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}
// A 12-point radial profile (a cosine bump), more lines to corrupt than the 3-point a1.dat.
std::string bump_profile() {
  std::string s = "12\n";
  for (int i = 0; i < 12; ++i)
    s += std::to_string(i * 1e-6) + " " + std::to_string(5e-9 * (1 + std::cos(i * 0.3))) + "\n";
  return s;
}
}  // namespace

TEST_CASE("corrupted a#.dat and w#.dat variants parse to an increasing profile or name file and line",
          "[disk][files][mutation]") {
  const auto dir = hdi::test::temp_folder("mutants_profile");
  const std::string path = (dir / "a1.dat").string();
  std::uint32_t seed = 20261222;
  for (const std::string& text : {slurp(hdi::test::disk_data("a1.dat")), bump_profile()}) {
    const auto tally = hdi::test::run_mutants(text, 150, seed++, path, [&](const std::string& v) {
      write(path, v);
      const RadialProfile p = read_radial_profile(path);
      CHECK(p.radius.size() >= 2);
      CHECK(p.radius.size() == p.height.size());
      CHECK(increasing(p.radius));
      CHECK(p.radius.front() >= 0);
      CHECK(finite(p.height));
      CHECK(p.validate().empty());
    });
    INFO("parsed " << tally.parsed << ", refused " << tally.refused);
    CHECK(tally.refused > 0);
  }
}

TEST_CASE("corrupted wave.def variants parse to a usable track profile or name file and line",
          "[disk][files][mutation]") {
  const auto dir = hdi::test::temp_folder("mutants_wave");
  const std::string path = (dir / "wave.def").string();
  SECTION("1-D: position height records") {
    const auto tally = hdi::test::run_mutants(
        slurp(hdi::test::disk_data("wave1d.def")), 150, 7, path, [&](const std::string& v) {
          write(path, v);
          const TrackProfile t = read_track_profile(path);
          CHECK_FALSE(t.empty());
          CHECK(std::isfinite(t.first_position()));
          CHECK(std::isfinite(t.height(t.first_position() + 1e-4, 0.02)));
        });
    CHECK(tally.refused > 0);
  }
  SECTION("2-D: nfx x nfy heights and the radii") {
    const auto tally = hdi::test::run_mutants(
        slurp(hdi::test::disk_data("wave2d.def")), 150, 8, path, [&](const std::string& v) {
          write(path, v);
          const TrackProfile t = read_track_profile_2d(path, 3, 3);
          CHECK(t.is_two_dimensional());
          CHECK(std::isfinite(t.height(t.first_position() + 1e-4, 20.1e-3)));
        });
    CHECK(tally.refused > 0);
  }
}

TEST_CASE("corrupted shock tables parse to increasing times or name file and line",
          "[disk][shock][mutation]") {
  const auto dir = hdi::test::temp_folder("mutants_shock");
  const std::string path = (dir / "shock.dat").string();
  const auto tally = hdi::test::run_mutants(slurp(hdi::test::disk_data("shock_table.dat")), 150, 9, path,
                                            [&](const std::string& v) {
                                              write(path, v);
                                              const ShockParams p = read_shock_table(path);
                                              CHECK(p.table_times.size() >= 2);
                                              CHECK(p.table_times.size() == p.table_accelerations.size());
                                              CHECK(increasing(p.table_times));
                                              CHECK(finite(p.table_accelerations));
                                            });
  CHECK(tally.refused > 0);
}
