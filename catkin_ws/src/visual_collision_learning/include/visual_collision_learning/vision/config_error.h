#pragma once

#include "visual_collision_learning/common/config_error.h"

namespace visual_collision_learning {
namespace vision {

using ::visual_collision_learning::ConfigError;
using ::visual_collision_learning::mustBe;

}  // namespace vision
}  // namespace visual_collision_learning
