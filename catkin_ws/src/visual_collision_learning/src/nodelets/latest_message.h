#pragma once
// The last message of a topic, for a nodelet that only ever wants the newest (the camera image to draw on, the
// camera_info); it arrives on its own callback, hence its own lock.
#include <ros/ros.h>

#include <mutex>
#include <string>

namespace visual_collision_learning {

template <class M>
class LatestMessage {
 public:
  using ConstPtr = boost::shared_ptr<const M>;
  LatestMessage(ros::NodeHandle& nh, const std::string& topic)
      : sub_(nh.subscribe<M>(topic, 1, [this](const ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          last_ = m;
        })) {}
  /// nullptr before the first message.
  ConstPtr get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }

 private:
  mutable std::mutex mutex_;
  ConstPtr last_;
  ros::Subscriber sub_;  // last: unsubscribed first, while the rest still exists
};

}  // namespace visual_collision_learning
