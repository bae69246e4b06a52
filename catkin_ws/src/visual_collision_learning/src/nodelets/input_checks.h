#pragma once

// Checks of incoming messages before anything is done with them: why a message cannot be used, or "" when it can.
// A nodelet refuses such a message with a throttled error naming the problem and changes nothing else (no state
// update, no output), so that one bad publisher on a topic cannot crash the manager or poison a model. No ROS node
// handles: unit-tested in test/nodelets/input_checks_test.cpp.
#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/FeatureFrame.h"
#include "visual_collision_learning/JacobianGrid.h"
#include "visual_collision_learning/MotorCommand.h"
#include "visual_collision_learning/ReachGoal.h"
#include "visual_collision_learning/StepResult.h"

#include <boost/function.hpp>
#include <boost/shared_ptr.hpp>
#include <ros/console.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>

#include <string>
#include <utility>

namespace visual_collision_learning {

/// For an accepted step, "command <id>: " then a non-finite joint value (q_before, q_after, dq_commanded) or fewer or
/// more than two joints in q_before and q_after; "" for a refused one (nothing moved; its readings may be unknown).
std::string problemOf(const StepResult& step);
/// For any step, refused ones too, "command <id>: " then the counts of q_before, q_after and dq_commanded when they
/// are not 2 each; "" when they are. For a learner that reads every step's joints (the collision learner).
std::string jointCountProblem(const StepResult& step);
/// "command <id>: " then a non-finite q, or an unknown mode.
std::string problemOf(const MotorCommand& command);
/// "command <id>: " then, for a found body, a non-finite position, displacement, mean_displacement or confidence.
std::string problemOf(const BodyObservation& body);
/// A non-finite position (or velocity / effort), or names and positions of different lengths.
std::string problemOf(const sensor_msgs::JointState& joints);
/// A zero width or height, or a focal length (K[0], K[4]) that is not finite and positive.
std::string problemOf(const sensor_msgs::CameraInfo& info);
/// What fromMessage (feature_conversions.h) refuses in it: descriptors that do not fit the keypoints, a non-finite
/// keypoint or descriptor value.
std::string problemOf(const FeatureFrame& frame);
/// What fromMessage (jacobian_conversions.h) refuses in it: arrays that do not fit the spec, a spec out of range, a
/// valid cell with a non-finite J.
std::string problemOf(const JacobianGrid& grid);
/// A target that is not a finite pixel.
std::string problemOf(const ReachGoal& goal);

/// An image whose bytes cannot be what its header says (cv_bridge trusts the header and would read past a short
/// buffer): empty, an encoding sensor_msgs::image_encodings does not know, a step of less than width * bytes per
/// pixel, or data of other than step * height bytes.
std::string problemOf(const sensor_msgs::Image& image);
/// An image SIFT can take: problemOf(image) is "", the encoding rgb8, bgr8 or mono8, and, when `info` is given
/// (the camera's latest camera_info, as long as it is itself usable), the camera_info's width and height.
std::string imageProblem(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo* info);

namespace detail {
template <typename M>
auto problemIfAny(const M& m, int) -> decltype(problemOf(m)) { return problemOf(m); }
template <typename M>
std::string problemIfAny(const M&, long) { return ""; }
}  // namespace detail
/// problemOf(m) for the message types above, "" for any other (nothing to check).
template <typename M>
std::string problemIfAny(const M& m) { return detail::problemIfAny(m, 0); }

/// A subscription callback that refuses a message M whose problemOf() is not empty — a throttled error "<name>:
/// <topic> refused: <problem>" under the nodelet's logger `name`, nothing else — and hands every other one to `use`.
/// The throttle is per call site (each `use` is a lambda of its own type).
template <typename M, typename Use>
boost::function<void(const boost::shared_ptr<const M>&)> refusingBad(const std::string& name, std::string topic, Use use) {
  return [name, topic = std::move(topic), use](const boost::shared_ptr<const M>& m) {
    const std::string problem = problemOf(*m);
    if (problem.empty()) return use(m);
    ROS_ERROR_THROTTLE_NAMED(1.0, name, "%s: %s refused: %s", name.c_str(), topic.c_str(), problem.c_str());
  };
}

}  // namespace visual_collision_learning
