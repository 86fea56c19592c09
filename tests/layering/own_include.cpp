// Compiles with the include path of hdi::airbearing alone: its own headers are reachable.
#include "hdi/airbearing/geometry.hpp"
int main() { return hdi::airbearing::Point2{}.x == 0.0 ? 0 : 1; }
