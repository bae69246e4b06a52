#pragma once

#include "visual_collision_learning/jacobian/cell_jacobian.h"
#include "visual_collision_learning/jacobian/jacobian_grid.h"
#include "visual_collision_learning/jacobian/online_jacobian_grid.h"

#include <Eigen/Core>

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace jacobian {

/// Everything JacobianEstimator needs; a nodelet reads it once and passes it in.
struct JacobianEstimatorConfig {
  JacobianGridSpec grid;  ///< the n1 x n2 nodes over the arm's joint range
  /// A sample belongs to the node nearest to its start posture q when max_k |q_k - q_node,k| <= this [rad];
  /// in (0, 0.5).
  double assign_tolerance_rad = 1e-3;
  int min_samples = 4;       ///< a node's cell is (re-)estimated from the moment it holds this many samples; [2, 1000]
  /// Commands that moved a joint by more than this are no samples [rad], in (0, pi]: Eq. 3 is a linearisation
  /// over small test displacements, and a tracked body is also seen across repositioning moves.
  double max_joint_step_rad = 0.2;
  CellJacobianParams cell;   ///< the least-squares fit of each cell (estimateCellJacobian)
  bool online_enabled = false;  ///< keep an OnlineJacobianGrid copy that learns from every sample off the nodes
  OnlineJacobianParams online;  ///< its Broyden updates (used only when online_enabled)
  std::string model_path;       ///< where save() writes the batch grid (saveJacobianGrid); empty: never

  /// Throws ConfigError naming the first field out of range ("jacobian_grid.*", "jacobian_estimator.*",
  /// "cell_jacobian.*", "online_jacobian.*").
  void validate() const;
};

/// What the grids predicted for one command *before* learning from it (the `predictions` topic's content).
struct JacobianPredictionRecord {
  Eigen::Vector2d q = Eigen::Vector2d::Zero();            ///< posture before the command [rad]
  Eigen::Vector2d dq = Eigen::Vector2d::Zero();           ///< joint displacement that happened [rad]
  Eigen::Vector2d dx_observed = Eigen::Vector2d::Zero();  ///< the body's observed image displacement [px]
  /// J_batch(q) dq [px]; NaN when the batch grid had no valid cell.
  Eigen::Vector2d dx_batch = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// J_online(q) dq [px]; NaN without an online grid (disabled, or no valid cell to start from).
  Eigen::Vector2d dx_online = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool assigned = false;  ///< the sample went to the node at q (within assign_tolerance_rad)
};

/// What one JacobianEstimator::learn() did.
struct JacobianLearnResult {
  /// False when the command did not move the arm (|dq| < 1e-9 rad, e.g. blocked: not a sample of the free-motion
  /// model, paper Eq. 5); then nothing was learnt and nothing else below is set.
  bool sample = false;
  JacobianPredictionRecord prediction;  ///< made before the sample was learnt
  Eigen::Vector2i node = Eigen::Vector2i::Constant(-1);  ///< the node the sample went to; (-1, -1) when !assigned
  bool cell_estimated = false;  ///< the node held >= min_samples samples, so its cell was re-estimated
  CellJacobianResult estimate;  ///< that estimate when cell_estimated (an invalid one carries its reason)
  /// The new valid-cell count when cell_estimated and the count changed since the last report to a multiple of n2
  /// or to all cells (progress worth a log line); empty otherwise.
  std::optional<int> valid_cells_report;
  bool online_updated = false;  ///< the online grid learnt the (off-node) sample
};

/// An arrow for rviz: where cell `cell` predicts the body goes for a test displacement of one joint, drawn from
/// where the body was first seen at that node.
struct JacobianArrow {
  int cell = 0;   ///< row-major cell index (JacobianGridSpec::index)
  int joint = 0;  ///< 0: +kArrowStepRad[0] on q1, 1: +kArrowStepRad[1] on q2
  Eigen::Vector2d from_px = Eigen::Vector2d::Zero();  ///< [px]
  Eigen::Vector2d to_px = Eigen::Vector2d::Zero();    ///< from_px + J dq [px]
};

/// The joint displacements the arrows show: about 5 deg on q1 and 10 deg on q2 (the paper's test moves) [rad].
inline constexpr double kArrowStepRad[2] = {0.0873, 0.1745};

/// Learns the image-Jacobian grid from probes (paper §3.2), the part of the estimator nodelet that knows no ROS.
///
/// Every command that moved the arm from q by dq, with the body seen to move by dx, is a sample. If q lies within
/// assign_tolerance_rad of its nearest node (i, j), the sample joins that node's list, and once the node holds
/// min_samples of them its cell is re-estimated from all of them (estimateCellJacobian, Eq. 3-4). A sample off the
/// nodes refines the online copy instead (Broyden; OnlineJacobianGrid), when one is kept. Before any of that the
/// prediction J(q) dq of both grids is recorded, so that it never saw the sample it is graded on.
/// The online copy starts from the batch grid once that has a valid cell (at load()), and restarts from it whenever
/// a cell is re-estimated while every cell is valid. Not thread-safe: the caller locks.
/// Why a grid of spec `file` cannot stand for the `configured` one ("for another arm or grid: ..." with both
/// specs), or "" when they agree (n1, n2 equal; q_min, q_max within 1e-9 rad).
std::string specMismatch(const JacobianGridSpec& file, const JacobianGridSpec& configured);

class JacobianEstimator {
 public:
  /// An empty grid (every cell invalid). @throws ConfigError when the config is out of range.
  explicit JacobianEstimator(const JacobianEstimatorConfig& config);

  /// Replaces the grid with a saved one, forgetting the samples and first-seen pixels; the online copy (if enabled)
  /// starts from it when it has a valid cell.
  /// @throws JacobianGridFileError when the file cannot be loaded, or when it is for another arm or grid (its n1,
  /// n2, q_min or q_max differ from the configured grid's, specMismatch): the grid stays as it was, and if `path`
  /// is the model path saving is switched off, so that the file (which may be repaired by hand) is never
  /// overwritten.
  void load(const std::string& path);

  /// Learns from one command (see the class comment).
  /// @param q_before joint readings before the command [rad]
  /// @param q_after joint readings after it [rad]
  /// @param dx_px the body's image displacement over the command [px]
  /// @param body_position_px where the body was seen after the command [px] (the node's arrow origin, first time)
  /// @throws std::invalid_argument when q_before is not finite, or dq or dx is not finite for an online update.
  JacobianLearnResult learn(const Eigen::Vector2d& q_before, const Eigen::Vector2d& q_after,
                            const Eigen::Vector2d& dx_px, const Eigen::Vector2d& body_position_px);

  /// The batch grid: one least-squares estimate per node.
  const JacobianGrid& grid() const { return grid_; }
  /// The online copy, nullptr when there is none (disabled, or the batch grid had no valid cell yet).
  const OnlineJacobianGrid* online() const { return online_.get(); }
  /// The samples of node index k (JacobianGridSpec::index): joint displacements [rad], image displacements [px].
  /// @throws std::out_of_range when k is outside the grid.
  const std::vector<Eigen::Vector2d>& nodeDq(int k) const { return dq_.at(static_cast<std::size_t>(k)); }
  const std::vector<Eigen::Vector2d>& nodeDx(int k) const { return dx_.at(static_cast<std::size_t>(k)); }
  /// Where the body was first seen after a sample of each node [px], row-major; NaN for a node never sampled.
  const std::vector<Eigen::Vector2d>& nodePixels() const { return node_pixel_; }

  /// Two arrows (q1, q2) per valid cell whose node has a first-seen pixel, in cell order: from that pixel to
  /// pixel + J (kArrowStepRad[joint] e_joint).
  std::vector<JacobianArrow> arrows() const;

  /// True when a cell changed since the last save().
  bool dirty() const { return dirty_; }
  /// Clears dirty(), then writes the batch grid to the model path (creating its folder) unless that is empty or
  /// was switched off by load(). @throws std::runtime_error naming the file when it cannot be written.
  void save();
  /// The file save() writes; empty when saving is off.
  const std::string& modelPath() const { return model_path_; }

 private:
  void resetTables();

  JacobianEstimatorConfig config_;
  JacobianGrid grid_;
  std::vector<std::vector<Eigen::Vector2d>> dq_, dx_;  // samples per node
  std::vector<Eigen::Vector2d> node_pixel_;
  std::unique_ptr<OnlineJacobianGrid> online_;
  std::string model_path_;
  bool dirty_ = false;
  int last_reported_valid_ = -1;
};

}  // namespace jacobian
}  // namespace visual_collision_learning
