#include "learning_switches.h"

#include "visual_collision_learning/LearningSwitch.h"

namespace visual_collision_learning {

LearningSwitches::LearningSwitches(ros::NodeHandle& private_nh, bool replay) : replay_(replay) {
  pub_ = private_nh.advertise<LearningSwitch>("learning", 10);
  if (!replay_) return;
  recorded_sub_ = private_nh.subscribe<LearningSwitch>("recorded_learning", 10, [this](const LearningSwitchConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m->after_id < last_id_) {
      ROS_WARN("learning %s after command %u came when command %u was processed: the re-run learns from other commands "
               "than the live run did", m->learning ? "on" : "off", m->after_id, last_id_);
    }
    recorded_.push_back(Switch{m->learning != 0, m->after_id});
  });
}

void LearningSwitches::announce(bool learning, std::uint32_t after_id) {
  LearningSwitchPtr msg(new LearningSwitch);
  msg->header.stamp = ros::Time::now();
  msg->learning = learning;
  msg->after_id = after_id;
  pub_.publish(LearningSwitchConstPtr(msg));
}

void LearningSwitches::applyBefore(std::uint32_t id, const std::function<void(bool)>& apply) {
  std::deque<Switch> due;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_id_ = id;
    while (!recorded_.empty() && id > recorded_.front().after_id) {
      due.push_back(recorded_.front());
      recorded_.pop_front();
    }
  }
  for (const Switch& s : due) apply(s.learning);
}

}  // namespace visual_collision_learning
