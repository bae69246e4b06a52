#pragma once

// The collision learner's messages: its StepInput from the paired frames, step and body; collision_state
// from its StepReport; the memory's rviz markers from depth; a small buffer of images by stamp.

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/CollisionState.h"
#include "visual_collision_learning/collision/collision_learner.h"
#include "visual_collision_learning/collision/step_assembler.h"

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <map>
#include <mutex>
#include <optional>

namespace visual_collision_learning {

/// Keeps the last `capacity` images by stamp.
class ImageBuffer {
 public:
  explicit ImageBuffer(std::size_t capacity) : capacity_(capacity) {}
  void put(const sensor_msgs::ImageConstPtr& image);
  /// nullptr when no image of that stamp is kept.
  sensor_msgs::ImageConstPtr get(const ros::Time& stamp) const;

 private:
  std::size_t capacity_;
  std::map<ros::Time, sensor_msgs::ImageConstPtr> images_;
};

/// The paper's Figure 4 drawn over the left image (rgb8): emerged, dropped, memorised and recognised features.
/// @throws cv_bridge::Exception when the image cannot be read as rgb8.
sensor_msgs::ImagePtr collisionDebugImage(const sensor_msgs::ImageConstPtr& image, const std_msgs::Header& header,
                                          const vision::FeatureSet& after, const collision::StepReport& report);

/// A body observation as the learner's StepAssembler takes it; before_px is set for a found body.
collision::BodyReading toBodyReading(const BodyObservation& msg);

/// The learner's input for one paired command: commanded dq, joint readings, the body observation if any.
collision::StepInput toStepInput(const vision::FeatureSet& before, const vision::FeatureSet& after,
                                 const vision::StepInfo& step, const std::optional<collision::BodyReading>& body);

CollisionStatePtr toCollisionState(const collision::StepReport& report, const std_msgs::Header& header, std::uint32_t id);

/// The memorised features as 3-D points (stereo depth at the keypoint, left optical frame), for rviz.
class MemoryMarkers {
 public:
  /// Adds frame.keypoints[i] for each i, where the depth (32FC1 [m]) is finite; others are skipped.
  void add(const vision::FeatureSet& frame, const std::vector<int>& indices, const sensor_msgs::Image& depth,
           const sensor_msgs::CameraInfo& info);
  /// One SPHERE_LIST in the depth image's frame.
  visualization_msgs::MarkerArrayPtr message(const std_msgs::Header& header) const;
  std::size_t size() const { return points_.size(); }

 private:
  std::vector<geometry_msgs::Point> points_;
  std::string frame_;
};

/// The learner's pictures: collision_learner/debug_image (Figure 4, while someone looks) and the memory as 3-D
/// markers (collision_learner/markers, latched). Keeps the last few left and depth images and the camera_info
/// for that; it reads them on its own callbacks, hence its own lock.
class CollisionPictures {
 public:
  CollisionPictures(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
  /// Draws one processed command: `after` is its frame, stamped as `header`.
  void show(const vision::FeatureSet& after, const collision::StepReport& report, const std_msgs::Header& header);

 private:
  std::mutex mutex_;
  ImageBuffer images_{8}, depths_{8};
  sensor_msgs::CameraInfoConstPtr info_;
  MemoryMarkers markers_;
  ros::Publisher debug_pub_, markers_pub_;
  ros::Subscriber image_sub_, depth_sub_, info_sub_;
};

}  // namespace visual_collision_learning
