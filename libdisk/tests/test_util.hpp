#pragma once
#include <string>

namespace hdi::test {
inline std::string disk_data(const std::string& name) {
  return std::string(HDI_SOURCE_DIR) + "/libdisk/tests/data/" + name;
}
}  // namespace hdi::test
