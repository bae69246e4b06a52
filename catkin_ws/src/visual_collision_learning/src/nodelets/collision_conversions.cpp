#include "collision_conversions.h"

#include "visual_collision_learning/collision/collision_debug_drawer.h"

#include <boost/make_shared.hpp>
#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace visual_collision_learning {

void ImageBuffer::put(const sensor_msgs::ImageConstPtr& image) {
  images_[image->header.stamp] = image;
  while (images_.size() > capacity_) images_.erase(images_.begin());
}

sensor_msgs::ImageConstPtr ImageBuffer::get(const ros::Time& stamp) const {
  auto it = images_.find(stamp);
  return it == images_.end() ? nullptr : it->second;
}

sensor_msgs::ImageConstPtr ImageBuffer::nearest(const ros::Time& stamp, const ros::Duration& tolerance) const {
  sensor_msgs::ImageConstPtr best;
  ros::Duration best_gap;
  const auto from = images_.lower_bound(stamp - tolerance);
  for (auto it = from; it != images_.end() && it->first <= stamp + tolerance; ++it) {
    const ros::Duration gap = it->first > stamp ? it->first - stamp : stamp - it->first;
    if (!best || gap < best_gap) {
      best = it->second;
      best_gap = gap;
    }
  }
  return best;
}

sensor_msgs::ImagePtr collisionDebugImage(const sensor_msgs::ImageConstPtr& image, const std_msgs::Header& header,
                                          const vision::FeatureSet& after, const collision::StepReport& report) {
  const cv::Mat rgb = cv_bridge::toCvShare(image, sensor_msgs::image_encodings::RGB8)->image;
  return cv_bridge::CvImage(header, sensor_msgs::image_encodings::RGB8,
                            collision::drawCollisionDebugImage(rgb, after, report)).toImageMsg();
}

collision::BodyReading toBodyReading(const BodyObservation& msg) {
  collision::BodyReading r;
  r.id = msg.id;
  r.found = msg.found;
  r.position_px = Eigen::Vector2d(msg.position.x, msg.position.y);
  if (r.found) r.before_px = r.position_px - Eigen::Vector2d(msg.displacement.x, msg.displacement.y);
  r.members.assign(msg.members.begin(), msg.members.end());
  return r;
}

collision::StepInput toStepInput(const vision::FeatureSet& before, const vision::FeatureSet& after,
                                 const vision::StepInfo& step, const std::optional<collision::BodyReading>& body) {
  collision::StepInput in;
  in.before = before;
  in.after = after;
  if (body && body->found) {
    in.body_after.known = true;
    in.body_after.position_px = body->position_px;
    if (body->before_px && body->before_px->allFinite()) in.body_before = {true, *body->before_px};
  }
  in.q_before = step.q_before;
  in.q_after = step.q_after;
  in.dq_commanded = step.dq_commanded;
  return in;
}

CollisionStatePtr toCollisionState(const collision::StepReport& r, const std_msgs::Header& header, std::uint32_t id) {
  CollisionStatePtr m = boost::make_shared<CollisionState>();
  m->header = header;
  m->id = id;
  m->assessed = r.evaluated;
  m->model_names = r.model_names;
  m->model_errors_px = r.switching.errors;
  m->responsibilities = r.switching.responsibilities;
  m->responsible_model = r.responsible_model < 0 ? 0u : static_cast<std::uint32_t>(r.responsible_model);
  m->blocked = r.blocked;
  m->predicted_motion_px = {r.predicted_motion_px.x(), r.predicted_motion_px.y()};
  m->observed_motion_px = {r.observed_motion_px.x(), r.observed_motion_px.y()};
  m->joints_moved = !r.joints_blocked;
  m->body_position.x = r.body_tracked.known ? r.body_tracked.position_px.x() : std::nan("");
  m->body_position.y = r.body_tracked.known ? r.body_tracked.position_px.y() : std::nan("");
  m->emerged_counted = r.emerged_counted;
  m->emerged = static_cast<std::uint32_t>(r.emerged.size());
  m->noise_filtered = static_cast<std::uint32_t>(r.filtered.dropped.size());
  m->memorised = static_cast<std::uint32_t>(r.memorised.size());
  m->memory_size = static_cast<std::uint32_t>(r.memory_size);
  for (const collision::Recognition& rec : r.recognitions) {
    m->recognizer_names.push_back(rec.recognizer);
    m->recognizer_collision.push_back(rec.collision);
    m->recognizer_score.push_back(rec.score);
  }
  if (!r.recognitions.empty()) {
    const collision::Recognition& first = r.recognitions.front();
    m->recognizer = first.recognizer;
    m->collision = first.collision;
    for (const Eigen::Vector2d& p : first.positions_px) {
      geometry_msgs::Point point;
      point.x = p.x();
      point.y = p.y();
      m->collision_features.push_back(point);
    }
  }
  m->processing_ms = r.processing_ms;
  return m;
}

void MemoryMarkers::add(const vision::FeatureSet& frame, const std::vector<int>& indices,
                        const collision::DepthImage& depth, const std::string& frame_id) {
  frame_ = frame_id;
  for (int i : indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= frame.size()) continue;
    const vision::Keypoint& k = frame.keypoints[static_cast<std::size_t>(i)];
    const auto x = depth.pointAt(k.x, k.y);
    if (!x) continue;
    geometry_msgs::Point p;
    p.x = x->x();
    p.y = x->y();
    p.z = x->z();
    points_.push_back(p);
  }
}

visualization_msgs::MarkerArrayPtr MemoryMarkers::message(const std_msgs::Header& header) const {
  visualization_msgs::MarkerArrayPtr array = boost::make_shared<visualization_msgs::MarkerArray>();
  visualization_msgs::Marker m;
  m.header.stamp = header.stamp;
  m.header.frame_id = frame_.empty() ? header.frame_id : frame_;
  m.ns = "collision_features";
  m.id = 0;
  m.type = visualization_msgs::Marker::SPHERE_LIST;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 0.006;
  m.color.r = 1.0f;
  m.color.g = 0.1f;
  m.color.b = 0.1f;
  m.color.a = 1.0f;
  m.points = points_;
  array->markers.push_back(m);
  return array;
}

collision::DepthImage toDepthImage(const sensor_msgs::Image& depth, const sensor_msgs::CameraInfo& info) {
  collision::DepthImage d;
  d.width = static_cast<int>(depth.width);
  d.height = static_cast<int>(depth.height);
  const std::size_t n = static_cast<std::size_t>(depth.width) * depth.height;
  const bool metres = depth.encoding == sensor_msgs::image_encodings::TYPE_32FC1;
  if (!metres && depth.encoding != sensor_msgs::image_encodings::TYPE_16UC1) {
    throw std::invalid_argument("depth encoding '" + depth.encoding + "': expected 32FC1 [m] or 16UC1 [mm]");
  }
  const std::size_t bytes = metres ? 4 : 2;
  if (depth.step < depth.width * bytes || depth.data.size() < static_cast<std::size_t>(depth.step) * depth.height) {
    throw std::invalid_argument("depth image of " + std::to_string(depth.width) + " x " + std::to_string(depth.height) +
                                " holds " + std::to_string(depth.data.size()) + " bytes (step " + std::to_string(depth.step) + ")");
  }
  if (depth.is_bigendian) throw std::invalid_argument("big-endian depth images are not supported");
  if (info.width != depth.width || info.height != depth.height) {
    throw std::invalid_argument("depth image " + std::to_string(depth.width) + " x " + std::to_string(depth.height) +
                                " but camera_info " + std::to_string(info.width) + " x " + std::to_string(info.height));
  }
  d.depth_m.resize(n);
  for (std::uint32_t v = 0; v < depth.height; ++v) {
    const std::uint8_t* row = depth.data.data() + static_cast<std::size_t>(v) * depth.step;
    for (std::uint32_t u = 0; u < depth.width; ++u) {
      float z;
      if (metres) {
        std::memcpy(&z, row + 4 * u, 4);
      } else {
        std::uint16_t mm;
        std::memcpy(&mm, row + 2 * u, 2);
        z = mm == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.001f * static_cast<float>(mm);
      }
      d.depth_m[static_cast<std::size_t>(v) * depth.width + u] = z;
    }
  }
  d.fx = info.K[0];
  d.fy = info.K[4];
  d.cx = info.K[2];
  d.cy = info.K[5];
  const std::string bad = d.validationError();
  if (!bad.empty()) throw std::invalid_argument(bad);
  return d;
}

std::shared_ptr<const collision::DepthImage> CollisionPictures::depthAt(const ros::Time& stamp) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (converted_.second && converted_.first == stamp) return converted_.second;
  const sensor_msgs::ImageConstPtr depth = depths_.nearest(stamp, depth_tolerance_);
  if (!depth || !info_) return nullptr;
  try {
    converted_ = {stamp, std::make_shared<const collision::DepthImage>(toDepthImage(*depth, *info_))};
  } catch (const std::invalid_argument& e) {
    ROS_ERROR_THROTTLE(5.0, "collision learner: depth refused: %s", e.what());
    return nullptr;
  }
  return converted_.second;
}

CollisionPictures::CollisionPictures(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
                                     const ros::Duration& depth_tolerance)
    : depth_tolerance_(depth_tolerance) {
  debug_pub_ = private_nh.advertise<sensor_msgs::Image>("debug_image", 2);
  markers_pub_ = private_nh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  auto keep = [this](ImageBuffer& buffer) {
    return [this, &buffer](const sensor_msgs::ImageConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      buffer.put(m);
    };
  };
  // The image only to draw the debug image; depth and intrinsics for the geometric recogniser and the markers.
  image_sub_ = nh.subscribe<sensor_msgs::Image>("stereo/left/image_raw", 4, keep(images_));
  depth_sub_ = nh.subscribe<sensor_msgs::Image>("stereo/depth/image_raw", 4, keep(depths_));
  info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>("stereo/left/camera_info", 1, [this](const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    info_ = m;
  });
}

void CollisionPictures::show(const vision::FeatureSet& after, const collision::StepReport& report,
                             const std_msgs::Header& header) {
  std::lock_guard<std::mutex> lock(mutex_);
  const sensor_msgs::ImageConstPtr depth = depths_.nearest(header.stamp, depth_tolerance_), image = images_.get(header.stamp);
  if (!report.memorised.empty() && depth && converted_.second && converted_.first == header.stamp) {
    markers_.add(after, report.memorised, *converted_.second, depth->header.frame_id);
    markers_pub_.publish(visualization_msgs::MarkerArrayConstPtr(markers_.message(header)));
  }
  if (debug_pub_.getNumSubscribers() > 0 && image) {
    debug_pub_.publish(collisionDebugImage(image, header, after, report));
  }
}

}  // namespace visual_collision_learning
