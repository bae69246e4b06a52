#pragma once

#include "visual_collision_learning/common/config_error.h"

namespace visual_collision_learning {
namespace collision {

using ::visual_collision_learning::ConfigError;
using ::visual_collision_learning::mustBe;

}  // namespace collision
}  // namespace visual_collision_learning
