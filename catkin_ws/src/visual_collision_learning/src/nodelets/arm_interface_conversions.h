#pragma once

// Messages of the PositionCommandAdapter nodelet to and from arm_interface:: core types.

#include "visual_collision_learning/MotorCommand.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/arm_interface/motion_monitor.h"

#include <std_msgs/Float64MultiArray.h>

#include <string>
#include <vector>

namespace visual_collision_learning {

arm_interface::ArmCommand toArmCommand(const MotorCommand& command);
/// The StepResult of `answer`, with `header` (stamped as the image the learners pair it with).
StepResultPtr toStepResult(const arm_interface::StepAnswer& answer, const std_msgs::Header& header);
/// ros_control's JointGroupPositionController command: the target posture [rad] in joint_names order, one
/// dimension labelled "joints".
std_msgs::Float64MultiArrayPtr toPositionCommand(const std::vector<double>& target);

}  // namespace visual_collision_learning
