#pragma once

// The evaluator's messages as evaluation's plain inputs (evaluation/run_inputs.h), and its verdicts as messages.
#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/BodyVerdict.h"
#include "visual_collision_learning/FeatureFrame.h"
#include "visual_collision_learning/MotorCommand.h"
#include "visual_collision_learning/evaluation/body_evaluation.h"
#include "visual_collision_learning/evaluation/run_inputs.h"
#include "visual_collision_learning/evaluation/timing_accumulator.h"

#include <Eigen/Core>
#include <ros/time.h>
#include <sensor_msgs/Image.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace visual_collision_learning {

inline std::int64_t stampOf(const ros::Time& t) { return static_cast<std::int64_t>(t.toNSec()); }

/// A two-joint array as a vector; NaN when it has another size.
template <typename V>
Eigen::Vector2d vec2(const V& v) {
  return v.size() == 2 ? Eigen::Vector2d(v[0], v[1]) : Eigen::Vector2d(NAN, NAN);
}

/// No copy: the cv::Mat shares the message's data, and the message lives as long as the result.
evaluation::SharedImage sharedImage(const sensor_msgs::ImageConstPtr& m, const std::string& encoding);

evaluation::BodyInput bodyInput(const BodyObservation& m);

/// A feature frame's stamp (its image's), processing and bare SIFT times [ms] and workers (0 in old bags: kept, the
/// accumulator reads it as 1).
evaluation::FrameTiming frameTiming(const FeatureFrame& m);

/// A motor command's send time (its header stamp; `arrival` when the sender left it zero) and mode.
evaluation::CommandTiming commandTiming(const MotorCommand& m, const ros::Time& arrival);

/// The CPU cores this process may run on (its affinity mask; std::thread::hardware_concurrency() when that is not
/// available; 0 when neither is known).
unsigned usableCores();

/// evaluation/body: the verdict on `body`, with its stamp, frame, id and matcher.
BodyVerdictConstPtr toVerdictMessage(const evaluation::BodyInput& body, const evaluation::BodyVerdict& v);

}  // namespace visual_collision_learning
