// A downstream program: reads a rail.dat through the installed (or embedded) hdisim libraries.
#include <cstdio>
#include <hdi/airbearing/rail_file.hpp>
#include <hdi/airbearing/surface.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  auto file = hdi::airbearing::read_rail_file(argv[1]);
  hdi::airbearing::SurfaceModel surface(file.geometry);
  std::printf("%zu rails, %zu pieces\n", file.geometry.rails.size(), surface.piece_count());
  return file.geometry.rails.empty() ? 1 : 0;
}
