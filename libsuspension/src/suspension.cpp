#include "hdi/suspension/suspension.hpp"

namespace hdi::suspension {
const char* library_version() { return "hdi::suspension 0.2.0"; }
const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::Ok: return "ok";
    case StepStatus::NotConverged: return "not converged";
  }
  return "?";
}
}  // namespace hdi::suspension
