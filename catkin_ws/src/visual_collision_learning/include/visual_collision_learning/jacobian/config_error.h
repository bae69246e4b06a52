#pragma once

#include "visual_collision_learning/common/config_error.h"

namespace visual_collision_learning {
namespace jacobian {

using ::visual_collision_learning::ConfigError;
using ::visual_collision_learning::mustBe;

}  // namespace jacobian
}  // namespace visual_collision_learning
