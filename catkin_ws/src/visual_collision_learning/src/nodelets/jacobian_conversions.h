#pragma once

#include "visual_collision_learning/JacobianGrid.h"
#include "visual_collision_learning/JacobianPrediction.h"
#include "visual_collision_learning/jacobian/jacobian_estimator.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <visualization_msgs/MarkerArray.h>

#include <vector>

namespace visual_collision_learning {

void toMessage(const jacobian::JacobianGrid& grid, JacobianGrid& msg);
/// Throws std::invalid_argument naming what does not fit (sizes, spec).
jacobian::JacobianGrid fromMessage(const JacobianGrid& msg);

/// JacobianPrediction (all but header and id) <-> the estimator's prediction record.
void toMessage(const jacobian::JacobianPredictionRecord& prediction, JacobianPrediction& msg);
jacobian::JacobianPredictionRecord fromMessage(const JacobianPrediction& msg);

/// Pixel (u, v) of the camera of `info` on its image plane drawn at 1 m: ((u - cx) / fx, (v - cy) / fy, 1) m in its
/// optical frame, where the markers of image-space things go.
geometry_msgs::Point onImagePlane(const sensor_msgs::CameraInfo& info, const Eigen::Vector2d& px);

/// The estimator's arrows as rviz markers on the image plane drawn at 1 m in front of the camera of `info`:
/// pixel (u, v) sits at ((u - cx) / fx, (v - cy) / fy, 1) m in its optical frame. Namespace "jacobian_q1" (red)
/// or "jacobian_q2" (green) by joint, id the cell index; shaft 3 mm, head 6 mm; one marker per arrow, in order.
void toMessage(const std::vector<jacobian::JacobianArrow>& arrows, const sensor_msgs::CameraInfo& info,
               const ros::Time& stamp, visualization_msgs::MarkerArray& msg);

}  // namespace visual_collision_learning
