#pragma once

// For config validation tests: which field a config's validate() names.

#include "visual_collision_learning/common/config_error.h"

#include <string>

namespace visual_collision_learning {
namespace testing {

/// The parameter named by the ConfigError that config.validate() throws, or "(accepted)" when it throws none.
template <typename Config>
std::string rejectedField(const Config& config) {
  try {
    config.validate();
  } catch (const ConfigError& e) {
    return e.parameter();
  }
  return "(accepted)";
}

}  // namespace testing
}  // namespace visual_collision_learning
