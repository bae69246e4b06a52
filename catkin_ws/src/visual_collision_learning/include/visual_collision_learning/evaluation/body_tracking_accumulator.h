#pragma once

#include "visual_collision_learning/common/json.h"
#include "visual_collision_learning/evaluation/surface_point.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace visual_collision_learning {
namespace evaluation {

/// What BodyTrackingAccumulator::block() writes, as numbers.
struct BodyTrackingSummary {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  int observations = 0;  ///< received, found or not
  int found = 0;         ///< of which found
  int modal_link = 0;    ///< the link (1 or 2) most found observations lie on; 0 when none lies on the arm
  double modal_link_rate = kNaN;  ///< found observations on the modal link / found; NaN without found ones
  double spread_mm = kNaN;        ///< RMS distance of the points on the modal link from their mean [mm]
  Eigen::Vector3d mean_point_in_link_m{kNaN, kNaN, kNaN};  ///< that mean, in the modal link's frame [m]
};

/// The `body_tracking` block (body/tracked: the tracked reference point of one part of the arm) or the
/// `body_cluster` block (the primary matcher's body: the motion cluster of Eq. 1-2, the baseline) of metrics.json:
/// does the observation stay on one material point of the arm? Ground truth: for each found observation, the
/// material point under its position (materialPointUnder(): its link from the labels, its depth, back-projected
/// through the frame's left camera and carried into that link's frame).
///
/// modal_link_rate is over every FOUND observation: one off the arm, without depth, or whose frame never came
/// (no addPoint()) counts against it, as a probe without a verdict counts as not found in body_extraction.
/// \f[ spread = \sqrt{\tfrac{1}{n} \textstyle\sum_k \|X_k - \bar X\|^2} \f] over the n points on the modal link.
///
/// `points_mm` lists the points themselves, for a picture (make_report.py's figures/body_tracking.png): every point on
/// either link, in the order addPoint() received them, while there are at most kMaxListedPoints; beyond that an
/// evenly spaced subsample of exactly kMaxListedPoints of them, point k of the list being point
/// \f$\lfloor k N / 1000 \rfloor\f$ of the N (deterministic: the same run writes the same list).
class BodyTrackingAccumulator {
 public:
  /// The most points `points_mm` lists.
  static constexpr std::size_t kMaxListedPoints = 1000;

  /// One observation as it arrives, found or not.
  void addObservation(bool found) {
    ++observations_;
    found_ += found;
  }
  /// The material point under one found observation's position: at most one per found observation.
  /// @throws std::invalid_argument when point.link is neither 1 nor 2.
  void addPoint(const MaterialPoint& point);

  /// Something to write: observations.
  bool hasData() const { return observations_ > 0; }
  /// Ties between the links go to link 1.
  BodyTrackingSummary summary() const;
  /// The modal link and the mean point on it, the reference of `jacobian.tracked_point`; nullopt when no found
  /// observation lies on the arm.
  std::optional<MaterialPoint> meanPoint() const;

  /// The points `points_mm` lists (see the class): all of them, or the subsample of kMaxListedPoints, in the order
  /// they came, each in its link's frame [m] as added (unrounded).
  std::vector<MaterialPoint> listedPoints() const;

  /// {observations, found, modal_link, modal_link_rate, spread_mm, mean_point_in_link_m: [x, y, z],
  /// points_mm: [[link, x, y], ...]}; modal_link, spread_mm and mean_point_in_link_m null when no found observation
  /// lies on the arm (modal_link_rate then 0, or null without found ones; points_mm then []). points_mm: the
  /// listedPoints() seen from above, link 1 or 2 and the point's x (along the link) and y (across it) in that link's
  /// frame, in [mm] rounded to 0.1 mm; off-arm observations have no point.
  Json block() const;

 private:
  int observations_ = 0;
  int found_ = 0;
  std::vector<MaterialPoint> points_;  // in the order they came, in their link's frame [m]
  std::array<int, 2> on_link_{{0, 0}};  // how many of points_ lie on link 1, link 2
};

}  // namespace evaluation
}  // namespace visual_collision_learning
