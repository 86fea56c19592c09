#include <catch2/catch.hpp>
#include <fstream>
#include <random>
#include <sstream>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;

namespace {
using hdi::test::slurp;
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}
std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// One corrupted variant of a file: each call applies one mutation chosen by the generator.
std::string mutate(const std::string& text, std::mt19937& rng) {
  auto lines = lines_of(text);
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  static const char* garbage[] = {"abc", "1e999", "-1", "0", "99999999", "1.5", "-7", "NaN", "", "1e-300",
                                  "3", "2147483648", "-0.0", "1,2", "*", "1.0E-3 4", "0.5"};
  switch (pick(7)) {
    case 0:  // delete a line
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())));
      return join(lines);
    case 1: {  // duplicate a line
      auto i = pick(lines.size());
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
      return join(lines);
    }
    case 2:  // truncate anywhere
      return text.substr(0, pick(text.size()));
    case 3: {  // replace one token
      auto i = pick(lines.size());
      std::istringstream in(lines[i]);
      std::vector<std::string> tok;
      for (std::string w; in >> w;) tok.push_back(w);
      if (tok.empty()) return text;
      tok[pick(tok.size())] = garbage[pick(sizeof garbage / sizeof *garbage)];
      std::string l;
      for (auto& t : tok) l += " " + t;
      lines[i] = l;
      return join(lines);
    }
    case 4: {  // swap two lines
      std::swap(lines[pick(lines.size())], lines[pick(lines.size())]);
      return join(lines);
    }
    case 5: {  // insert a garbage line
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())), garbage[pick(17)]);
      return join(lines);
    }
    default: {  // overwrite one byte with a printable character or a Latin-1 byte
      std::string s = text;
      s[pick(s.size())] = static_cast<char>(std::uniform_int_distribution<int>(32, 255)(rng));
      return s;
    }
  }
}
}  // namespace

TEST_CASE("hundreds of corrupted rail.dat variants never crash or hang and each parses or names its problem",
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
  std::mt19937 rng(20261212);
  int parsed = 0, refused = 0;
  for (const auto& src : sources) {
    for (int k = 0; k < 250; ++k) {
      std::string variant = mutate(src.text, rng);
      if (k % 3 == 0) variant = mutate(variant, rng);  // some get two mutations
      const std::string name = src.name + "-variant.dat";
      try {
        auto f = parse_rail_file(name, variant, src.opt);
        // What parses must be a usable geometry.
        SurfaceModel s(f.geometry);
        auto m = s.cell_moments({0, f.geometry.length / 8, 0, f.geometry.width / 8});
        CHECK(std::isfinite(m.mean_g(1)));
        ++parsed;
      } catch (const hdi::InputError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(e.file() == name);
        CHECK(what.rfind(name, 0) == 0);  // the message starts with the file name
        ++refused;
      }
    }
  }
  INFO("parsed " << parsed << ", refused " << refused);
  CHECK(refused > 400);  // most corruptions are detected
  CHECK(parsed + refused == 750);
}
