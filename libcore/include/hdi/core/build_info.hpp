#pragma once
/// \file What was built: hdisim's version and the commit of its sources, fixed when CMake configures the build
/// (libcore/CMakeLists.txt). Every result file records them (hdi::simulation::Provenance).
#include <string>

namespace hdi::core {

/// The project's version, e.g. "0.1.0".
const char* program_version();
/// `git describe --always --dirty` of the sources when the build was configured, e.g. "bb75e9f01234" or
/// "bb75e9f01234-dirty"; "unknown (not a git checkout)" when the sources are not a git checkout.
const char* program_commit();
/// "hdisim 0.1.0", the name result files give the program.
inline std::string program_name() { return std::string("hdisim ") + program_version(); }

}  // namespace hdi::core
