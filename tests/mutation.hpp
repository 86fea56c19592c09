#pragma once
// Test helper: corrupted variants of an input file, and the contract every reader keeps with them: a variant
// either parses (and the caller checks that what it parsed is usable) or is refused with an hdi::InputError
// naming the file and a line or a field. Nothing else may escape (no other exception, crash or hang).
// Deterministic: the variants follow from the seed.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <exception>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hdi/core/error.hpp"

namespace hdi::test {

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}
inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

/// One corrupted variant of a file: one mutation chosen by the generator (delete, duplicate, swap or insert a
/// line, truncate, replace a token by a bad or borderline value, overwrite a byte).
inline std::string mutate(const std::string& text, std::mt19937& rng) {
  auto lines = lines_of(text);
  if (lines.empty() || text.empty()) return text + "1\n";
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  static const char* garbage[] = {"abc", "1e999",    "-1",     "0",   "99999999",   "1.5",  "-7",
                                  "NaN", "",         "1e-300", "3",   "2147483648", "-0.0", "1,2",
                                  "*",   "1.0E-3 4", "0.5",    "= 1", "[x]",        "\"s"};
  constexpr std::size_t n_garbage = sizeof garbage / sizeof *garbage;
  switch (pick(7)) {
    case 0:  // delete a line
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())));
      return join_lines(lines);
    case 1: {  // duplicate a line
      auto i = pick(lines.size());
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
      return join_lines(lines);
    }
    case 2:  // truncate anywhere
      return text.substr(0, pick(text.size()));
    case 3: {  // replace one token
      auto i = pick(lines.size());
      std::istringstream in(lines[i]);
      std::vector<std::string> tok;
      for (std::string w; in >> w;) tok.push_back(w);
      if (tok.empty()) return text;
      tok[pick(tok.size())] = garbage[pick(n_garbage)];
      std::string l;
      for (auto& t : tok) l += " " + t;
      lines[i] = l;
      return join_lines(lines);
    }
    case 4:  // swap two lines
      std::swap(lines[pick(lines.size())], lines[pick(lines.size())]);
      return join_lines(lines);
    case 5:  // insert a garbage line
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())), garbage[pick(n_garbage)]);
      return join_lines(lines);
    default: {  // overwrite one byte with a printable character or a Latin-1 byte
      std::string s = text;
      s[pick(s.size())] = static_cast<char>(std::uniform_int_distribution<int>(32, 255)(rng));
      return s;
    }
  }
}

struct MutationTally {
  int parsed = 0, refused = 0;
};

/// Feeds `count` variants of `text` (a third of them mutated twice) to `read(variant)`, which parses it
/// (writing it to a file first if the reader takes a path) and CHECKs what it parsed; `files` are the names
/// the reader may put in InputError::file() (the path or name it was given; for a reader of several files,
/// e.g. a coordinate file whose count no longer matches its matrix files, each of them). Every refusal must
/// name one of them in file() and in the message and give a line or a field (unless the variant is blank);
/// any other exception fails; a variant taking over 5 s counts as a hang (each takes well under 10 ms: the
/// bound only catches a reader looping on a huge count).
template <class Read>
MutationTally run_mutants(const std::string& text, int count, std::uint32_t seed,
                          const std::vector<std::string>& files, Read read) {
  std::mt19937 rng(seed);
  MutationTally tally;
  for (int k = 0; k < count; ++k) {
    std::string variant = mutate(text, rng);
    if (k % 3 == 0) variant = mutate(variant, rng);
    INFO("variant " << k << " of " << files.front() << ":\n" << variant);
    const auto start = std::chrono::steady_clock::now();
    try {
      read(variant);
      ++tally.parsed;
    } catch (const hdi::InputError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(std::find(files.begin(), files.end(), e.file()) != files.end());
      CHECK(what.find(e.file()) != std::string::npos);
      // an empty file has no line to point at: it may be refused as a whole
      const bool blank = variant.find_first_not_of(" \t\r\n") == std::string::npos;
      CHECK((e.line() > 0 || !e.field().empty() || blank));
      ++tally.refused;
    } catch (const std::exception& e) {
      FAIL_CHECK("not an InputError: " << e.what());
    }
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 5.0);
  }
  return tally;
}
template <class Read>
MutationTally run_mutants(const std::string& text, int count, std::uint32_t seed, const std::string& file,
                          Read read) {
  return run_mutants(text, count, seed, std::vector<std::string>{file}, read);
}

}  // namespace hdi::test
