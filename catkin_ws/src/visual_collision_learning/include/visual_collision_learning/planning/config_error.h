#pragma once

#include "visual_collision_learning/common/config_error.h"

namespace visual_collision_learning {
namespace planning {

using ::visual_collision_learning::ConfigError;
using ::visual_collision_learning::mustBe;

}  // namespace planning
}  // namespace visual_collision_learning
