#include "evaluator_conversions.h"

#include <boost/make_shared.hpp>
#include <cv_bridge/cv_bridge.h>

#include <thread>

#include <sched.h>

namespace visual_collision_learning {

evaluation::SharedImage sharedImage(const sensor_msgs::ImageConstPtr& m, const std::string& encoding) {
  return {cv_bridge::toCvShare(m, encoding)->image, std::shared_ptr<const void>(m.get(), [m](const void*) {})};
}

evaluation::BodyInput bodyInput(const BodyObservation& m) {
  return {stampOf(m.header.stamp), m.header.frame_id, m.id, m.matcher, m.found != 0, {m.position.x, m.position.y},
          {m.displacement.x, m.displacement.y}, m.processing_ms};
}

evaluation::FrameTiming frameTiming(const FeatureFrame& m) {
  return {stampOf(m.header.stamp), m.processing_ms, m.sift_ms, m.workers};
}

evaluation::CommandTiming commandTiming(const MotorCommand& m, const ros::Time& arrival) {
  return {stampOf(m.header.stamp.isZero() ? arrival : m.header.stamp), m.mode == MotorCommand::RELATIVE};
}

unsigned usableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  const int n = sched_getaffinity(0, sizeof(set), &set) == 0 ? CPU_COUNT(&set) : 0;
  if (n > 0) return static_cast<unsigned>(n);
  return std::thread::hardware_concurrency();
}

BodyVerdictConstPtr toVerdictMessage(const evaluation::BodyInput& body, const evaluation::BodyVerdict& v) {
  BodyVerdictPtr verdict = boost::make_shared<BodyVerdict>();
  verdict->header.stamp.fromNSec(static_cast<std::uint64_t>(body.stamp_ns));
  verdict->header.frame_id = body.frame_id;
  verdict->id = body.id;
  verdict->matcher = body.matcher;
  verdict->found = v.found;
  verdict->near_link = v.near_link;
  verdict->on_link = v.on_link;
  verdict->distance_px = v.distance_px;
  return verdict;
}

}  // namespace visual_collision_learning
