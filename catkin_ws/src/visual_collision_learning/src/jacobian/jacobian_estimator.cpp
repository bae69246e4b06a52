#include "visual_collision_learning/jacobian/jacobian_estimator.h"

#include "visual_collision_learning/jacobian/config_error.h"
#include "visual_collision_learning/jacobian/jacobian_grid_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace visual_collision_learning {
namespace jacobian {

namespace {

/// Shorter joint displacements are no motion (a blocked command) [rad].
constexpr double kMinMotionRad = 1e-9;

}  // namespace

void JacobianEstimatorConfig::validate() const {
  grid.validate();
  if (!(assign_tolerance_rad > 0.0 && assign_tolerance_rad < 0.5)) {
    throw ConfigError("jacobian_estimator.assign_tolerance", mustBe("in (0, 0.5) [rad]", assign_tolerance_rad));
  }
  if (min_samples < 2 || min_samples > 1000) {
    throw ConfigError("jacobian_estimator.min_samples", mustBe("in [2, 1000]", min_samples));
  }
  if (!(max_joint_step_rad > 0.0 && max_joint_step_rad <= M_PI)) {
    throw ConfigError("jacobian_estimator.max_joint_step", mustBe("in (0, pi] [rad]", max_joint_step_rad));
  }
  cell.validate();
  online.validate();
}

JacobianEstimator::JacobianEstimator(const JacobianEstimatorConfig& config)
    : config_((config.validate(), config)), grid_(config.grid), model_path_(config.model_path) {
  resetTables();
}

void JacobianEstimator::resetTables() {
  const std::size_t n = static_cast<std::size_t>(grid_.spec().cellCount());
  dq_.assign(n, {});
  dx_.assign(n, {});
  node_pixel_.assign(n, Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
}

std::string specMismatch(const JacobianGridSpec& file, const JacobianGridSpec& configured) {
  auto text = [](const JacobianGridSpec& s) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%d x %d over q1 [%.6g, %.6g], q2 [%.6g, %.6g] rad", s.n1, s.n2, s.q_min[0],
                  s.q_max[0], s.q_min[1], s.q_max[1]);
    return std::string(buf);
  };
  const double tolerance = 1e-9;  // the file holds 17 digits: a value read back differs by rounding at most
  if (file.n1 == configured.n1 && file.n2 == configured.n2 && (file.q_min - configured.q_min).cwiseAbs().maxCoeff() <= tolerance &&
      (file.q_max - configured.q_max).cwiseAbs().maxCoeff() <= tolerance) {
    return "";
  }
  return "for another arm or grid: its grid is " + text(file) + ", the configured one " + text(configured);
}

void JacobianEstimator::load(const std::string& path) {
  try {
    JacobianGrid loaded = loadJacobianGrid(path);
    const std::string mismatch = specMismatch(loaded.spec(), config_.grid);
    if (!mismatch.empty()) throw JacobianGridFileError(path, mismatch);
    grid_ = std::move(loaded);
  } catch (...) {  // whatever went wrong, that file is not to be overwritten
    if (model_path_ == path) model_path_.clear();
    throw;
  }
  resetTables();
  if (config_.online_enabled && grid_.validCellCount() > 0) {
    online_ = std::make_unique<OnlineJacobianGrid>(grid_, config_.online);
  }
}

JacobianLearnResult JacobianEstimator::learn(const Eigen::Vector2d& q_before, const Eigen::Vector2d& q_after,
                                             const Eigen::Vector2d& dx_px, const Eigen::Vector2d& body_position_px) {
  JacobianLearnResult result;
  const Eigen::Vector2d& q = q_before;
  const Eigen::Vector2d dq = q_after - q;
  if (dq.norm() < kMinMotionRad || !(dq.cwiseAbs().maxCoeff() <= config_.max_joint_step_rad)) return result;
  result.sample = true;

  JacobianPredictionRecord& prediction = result.prediction;
  prediction.q = q;
  prediction.dq = dq;
  prediction.dx_observed = dx_px;
  const JacobianLookup batch = grid_.lookup(q);
  if (batch.valid) prediction.dx_batch = batch.J * dq;
  if (online_) {
    const JacobianLookup o = online_->lookup(q);
    if (o.valid) prediction.dx_online = o.J * dq;
  }

  const Eigen::Vector2i node = grid_.nearestNode(q);
  const JacobianGridSpec& spec = grid_.spec();
  prediction.assigned = (q - spec.nodePosture(node[0], node[1])).cwiseAbs().maxCoeff() <= config_.assign_tolerance_rad;
  if (prediction.assigned) {
    result.node = node;
    const std::size_t k = static_cast<std::size_t>(spec.index(node[0], node[1]));
    if (!node_pixel_[k].allFinite()) node_pixel_[k] = body_position_px;
    dq_[k].push_back(dq);
    dx_[k].push_back(dx_px);
    if (static_cast<int>(dq_[k].size()) >= config_.min_samples) {
      result.cell_estimated = true;
      result.estimate = estimateCellJacobian(dq_[k], dx_[k], config_.cell);
      grid_.setCell(node[0], node[1], JacobianCell::fromEstimate(result.estimate));
      const int valid = grid_.validCellCount();
      if (valid != last_reported_valid_ && (valid % spec.n2 == 0 || valid == spec.cellCount())) {
        result.valid_cells_report = valid;
        last_reported_valid_ = valid;
      }
      if (config_.online_enabled && valid == spec.cellCount()) {
        online_ = std::make_unique<OnlineJacobianGrid>(grid_, config_.online);  // restarts from the batch
      }
      dirty_ = true;
    }
  } else if (online_) {
    online_->update(q, dq, dx_px);  // after the prediction above, so that it was made without this sample
    result.online_updated = true;
  }
  return result;
}

std::vector<JacobianArrow> JacobianEstimator::arrows() const {
  std::vector<JacobianArrow> out;
  const std::vector<JacobianCell>& cells = grid_.cells();
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (!cells[k].valid || !node_pixel_[k].allFinite()) continue;
    for (int joint = 0; joint < 2; ++joint) {
      Eigen::Vector2d dq = Eigen::Vector2d::Zero();
      dq[joint] = kArrowStepRad[joint];
      JacobianArrow a;
      a.cell = static_cast<int>(k);
      a.joint = joint;
      a.from_px = node_pixel_[k];
      a.to_px = a.from_px + cells[k].J * dq;
      out.push_back(a);
    }
  }
  return out;
}

void JacobianEstimator::save() {
  dirty_ = false;
  if (model_path_.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(model_path_).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  saveJacobianGrid(grid_, model_path_);
}

}  // namespace jacobian
}  // namespace visual_collision_learning
