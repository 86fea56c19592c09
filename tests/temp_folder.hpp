#pragma once
// Test helper: scratch folders that belong to one test process. ctest runs every test case as its own process
// and in parallel, and two suites (two build trees, two users) may run on one machine: a fixed name under
// /tmp lets them overwrite each other's files. Every folder here lies under hdisim_test_<pid>_<clock> in the
// system temporary directory, which is removed with everything in it when the process ends.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <system_error>

namespace hdi::test {

/// The process's own scratch root, created on first use and removed at exit.
inline const std::filesystem::path& process_temp_root() {
  struct Root {
    std::filesystem::path path;
    Root() {
      const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
      path = std::filesystem::temp_directory_path() /
             ("hdisim_test_" + std::to_string(::getpid()) + "_" + std::to_string(stamp));
      std::filesystem::create_directories(path);
    }
    ~Root() {
      std::error_code ec;  // best effort: never throw from a destructor at exit
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}

/// A fresh empty folder `name` under the process's scratch root (emptied if it exists).
inline std::filesystem::path temp_folder(const std::string& name) {
  const auto dir = process_temp_root() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A path `name` under the process's scratch root that does not exist (for files and for "no such folder").
inline std::filesystem::path temp_path(const std::string& name) {
  const auto p = process_temp_root() / name;
  std::filesystem::remove_all(p);
  return p;
}

}  // namespace hdi::test
