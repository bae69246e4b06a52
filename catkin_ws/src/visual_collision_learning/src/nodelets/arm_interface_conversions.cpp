#include "arm_interface_conversions.h"

#include <boost/make_shared.hpp>

namespace visual_collision_learning {

arm_interface::ArmCommand toArmCommand(const MotorCommand& command) {
  arm_interface::ArmCommand c;
  c.id = command.id;
  c.mode = command.mode;
  c.q = command.q;
  return c;
}

StepResultPtr toStepResult(const arm_interface::StepAnswer& answer, const std_msgs::Header& header) {
  StepResultPtr result = boost::make_shared<StepResult>();
  result->header = header;
  result->id = answer.id;
  result->accepted = answer.accepted;
  result->clamped = answer.clamped;
  result->reason = answer.reason;
  result->q_before = answer.q_before;
  result->q_after = answer.q_after;
  result->dq_commanded = answer.dq_commanded;
  return result;
}

std_msgs::Float64MultiArrayPtr toPositionCommand(const std::vector<double>& target) {
  std_msgs::Float64MultiArrayPtr m = boost::make_shared<std_msgs::Float64MultiArray>();
  std_msgs::MultiArrayDimension dim;
  dim.label = "joints";
  dim.size = static_cast<std::uint32_t>(target.size());
  dim.stride = dim.size;
  m->layout.dim.push_back(dim);
  m->data = target;
  return m;
}

}  // namespace visual_collision_learning
