// Must NOT compile with the include path of hdi::airbearing: libdisk is a sibling, not a dependency.
#include "hdi/airbearing/geometry.hpp"
#include "hdi/disk/version.hpp"
int main() { return 0; }
