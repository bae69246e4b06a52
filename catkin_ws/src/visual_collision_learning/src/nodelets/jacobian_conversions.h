#pragma once

#include "visual_collision_learning/JacobianGrid.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"

namespace visual_collision_learning {

void toMessage(const jacobian::JacobianGrid& grid, JacobianGrid& msg);
/// Throws std::invalid_argument naming what does not fit (sizes, spec).
jacobian::JacobianGrid fromMessage(const JacobianGrid& msg);

}  // namespace visual_collision_learning
