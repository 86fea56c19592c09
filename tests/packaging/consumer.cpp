// A downstream program: reads a rail.dat and a run.dat through the installed (or embedded) hdisim libraries,
// and uses one function of every library, so that each of them links.
#include <cstdio>
#include <hdi/airbearing/rail_file.hpp>
#include <hdi/airbearing/surface.hpp>
#include <hdi/contact/version.hpp>
#include <hdi/disk/version.hpp>
#include <hdi/simulation/run_file.hpp>
#include <hdi/suspension/modal_suspension.hpp>

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  auto file = hdi::airbearing::read_rail_file(argv[1]);
  hdi::airbearing::SurfaceModel surface(file.geometry);
  const auto run = hdi::simulation::read_run_file(argv[2]);
  auto* read_modes = &hdi::suspension::read_modes_plain;  // resolved by the linker, not called
  std::printf("%zu rails, %zu pieces; run.dat grid %d x %d; %s, %s; %s\n", file.geometry.rails.size(),
              surface.piece_count(), run.nx, run.ny, hdi::disk::library_version(),
              hdi::contact::library_version(), read_modes != nullptr ? "suspension linked" : "no suspension");
  return file.geometry.rails.empty() || run.nx < 2 ? 1 : 0;
}
