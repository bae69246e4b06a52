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
  /// The image kept nearest to stamp within tolerance (ties: the earlier); nullptr when none is.
  sensor_msgs::ImageConstPtr nearest(const ros::Time& stamp, const ros::Duration& tolerance) const;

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

/// A depth image (32FC1 [m], or 16UC1 [mm] as RGB-D cameras publish it; 0 means no measurement) with the
/// intrinsics of camera_info's K, for the geometric recogniser. @throws std::invalid_argument naming what is wrong
/// (another encoding, a size that disagrees with its data or with camera_info, a K without focal lengths).
collision::DepthImage toDepthImage(const sensor_msgs::Image& depth, const sensor_msgs::CameraInfo& info);

/// The memorised features as 3-D points (stereo depth at the keypoint, left optical frame), for rviz.
class MemoryMarkers {
 public:
  /// Adds frame.keypoints[i] for each i where the depth holds a valid value; others are skipped. frame_id: the
  /// depth image's frame.
  void add(const vision::FeatureSet& frame, const std::vector<int>& indices, const collision::DepthImage& depth,
           const std::string& frame_id);
  /// One SPHERE_LIST in the depth image's frame.
  visualization_msgs::MarkerArrayPtr message(const std_msgs::Header& header) const;
  std::size_t size() const { return points_.size(); }

 private:
  std::vector<geometry_msgs::Point> points_;
  std::string frame_;
};

/// The learner's pictures: collision_learner/debug_image (Figure 4, while someone looks) and the memory as 3-D
/// markers (collision_learner/markers, latched). Keeps the last few left and depth images and the camera_info
/// for that, and gives the depth to the geometric recogniser; it reads them on its own callbacks, hence its own lock.
class CollisionPictures {
 public:
  /// depth_tolerance: a depth image stamped this far from its frame is still its (an RGB-D camera stamps the two
  /// streams apart; the collision learner's stamp_tolerance).
  CollisionPictures(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const ros::Duration& depth_tolerance);
  /// Draws one processed command: `after` is its frame, stamped as `header`.
  void show(const vision::FeatureSet& after, const collision::StepReport& report, const std_msgs::Header& header);
  /// The depth image of that stamp (or the nearest within depth_tolerance) with the camera's intrinsics; null when
  /// none is kept (or it cannot be read: then logged, throttled).
  std::shared_ptr<const collision::DepthImage> depthAt(const ros::Time& stamp);

 private:
  std::mutex mutex_;
  ImageBuffer images_{8}, depths_{16};  // a depth image waits for its frame's features, SIFT's latency
  std::pair<ros::Time, std::shared_ptr<const collision::DepthImage>> converted_;  // the last depthAt()
  sensor_msgs::CameraInfoConstPtr info_;
  ros::Duration depth_tolerance_;
  MemoryMarkers markers_;
  ros::Publisher debug_pub_, markers_pub_;
  ros::Subscriber image_sub_, depth_sub_, info_sub_;
};

}  // namespace visual_collision_learning
