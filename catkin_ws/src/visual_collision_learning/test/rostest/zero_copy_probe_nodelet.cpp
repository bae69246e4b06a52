// Test-only nodelet: loaded into the simulator's manager, it reports the address of every left image it
// receives. Equal to the address the simulator reports for the image it published, the message crossed
// the manager without a copy.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/UInt64MultiArray.h>

#include <cstdint>

namespace visual_collision_learning {

class ZeroCopyProbeNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    address_pub_ = getPrivateNodeHandle().advertise<std_msgs::UInt64MultiArray>("received_addresses", 20);
    image_sub_ = nh.subscribe("stereo/left/image_raw", 5, &ZeroCopyProbeNodelet::onImage, this);
  }

  void onImage(const sensor_msgs::Image::ConstPtr& image) {
    std_msgs::UInt64MultiArrayPtr out = boost::make_shared<std_msgs::UInt64MultiArray>();
    out->data = {reinterpret_cast<std::uint64_t>(image.get())};
    address_pub_.publish(std_msgs::UInt64MultiArrayConstPtr(out));
  }

  // Subscriptions
  ros::Subscriber image_sub_;
  // Publications
  ros::Publisher address_pub_;
};

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::ZeroCopyProbeNodelet, nodelet::Nodelet)
