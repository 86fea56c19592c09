#pragma once
// Test helpers: case folders built from the bundled tfc3 example in the temporary directory.
#include <filesystem>
#include <string>

#include "hdi/simulation/run_file.hpp"
#include "temp_folder.hpp"

namespace hdi::test {

inline std::string src(const std::string& rel) { return std::string(HDI_SOURCE_DIR) + "/" + rel; }

/// A fresh folder <name> in the process's scratch folder holding tfc3's rail.dat and the given run.dat.
inline std::filesystem::path case_folder(const std::string& name, const simulation::RunFile& run) {
  namespace fs = std::filesystem;
  const fs::path dir = temp_folder(name);
  fs::copy_file(src("examples/tfc3/rail.dat"), dir / "rail.dat");
  simulation::write_run_file((dir / "run.dat").string(), run);
  return dir;
}

/// The tfc3 case as shipped, on an n x n grid (coarser is faster), in a fresh folder test_<name>.
inline std::filesystem::path tfc3_case(const std::string& name, int n) {
  auto run = simulation::read_run_file(src("examples/tfc3/run.dat"));
  run.nx = run.ny = n;
  return case_folder("test_" + name, run);
}

}  // namespace hdi::test
