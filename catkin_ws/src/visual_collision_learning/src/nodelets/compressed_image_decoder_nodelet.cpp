// A camera streamed as sensor_msgs/CompressedImage (JPEG or PNG, as compressed_image_transport publishes it on
// <camera>/compressed) decoded back to sensor_msgs/Image for the learners. Debian 12 packages no compressed transport
// plugin for image_transport; this nodelet stands in for it, in the same manager as the adapter (launch/real_arm.launch
// camera_compressed:=true). A frame that cannot be decoded is refused with its reason; nothing else changes.
#include "param_reader.h"

#include "visual_collision_learning/arm_interface/compressed_image.h"

#include <cv_bridge/cv_bridge.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <string>

namespace visual_collision_learning {

class CompressedImageDecoderNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    try {
      ParamReader p = ParamReader::fromNodeHandle(getPrivateNodeHandle());
      p.rejectUnknown();
    } catch (const std::exception& e) {
      NODELET_FATAL("invalid parameter %s", e.what());
      throw;
    }
    image_pub_ = nh.advertise<sensor_msgs::Image>("image", 5);
    compressed_sub_ = nh.subscribe<sensor_msgs::CompressedImage>("compressed", 5, [this](const sensor_msgs::CompressedImageConstPtr& m) {
      try {
        const arm_interface::DecodedImage d = arm_interface::decodeCompressedImage(m->format, m->data);
        image_pub_.publish(sensor_msgs::ImageConstPtr(cv_bridge::CvImage(m->header, d.encoding, d.image).toImageMsg()));
      } catch (const std::exception& e) {
        NODELET_ERROR_THROTTLE(1.0, "%s: %s refused: %s", getName().c_str(), compressed_sub_.getTopic().c_str(), e.what());
      }
    });
    NODELET_INFO("decoding %s into %s", compressed_sub_.getTopic().c_str(), image_pub_.getTopic().c_str());
  }

  ros::Subscriber compressed_sub_;
  ros::Publisher image_pub_;
};

}  // namespace visual_collision_learning

PLUGINLIB_EXPORT_CLASS(visual_collision_learning::CompressedImageDecoderNodelet, nodelet::Nodelet)
