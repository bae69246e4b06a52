#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace visual_collision_learning {
namespace jacobian {

namespace {

/// Node positions closer than this to a node [node units] snap onto it, so that a node posture computed as
/// q_min + i * step (which need not give back exactly i) looks up cell i alone.
constexpr double kSnap = 1e-9;

std::string cellName(int i, int j) { return "(" + std::to_string(i) + ", " + std::to_string(j) + ")"; }

/// Position of q (already clamped) along one axis in node units, split into the lower node (in [0, n - 2]) and
/// the fraction t in [0, 1] towards the next one.
void locate(double q, double q_min, double step, int n, int& lower, double& t) {
  double u = (q - q_min) / step;
  const double nearest = std::round(u);
  if (std::abs(u - nearest) < kSnap) u = nearest;
  u = std::min(std::max(u, 0.0), static_cast<double>(n - 1));
  lower = std::min(static_cast<int>(std::floor(u)), n - 2);
  t = u - lower;
}

}  // namespace

JacobianGrid::JacobianGrid(const JacobianGridSpec& spec) : spec_(spec) {
  spec_.validate();
  cells_.resize(static_cast<std::size_t>(spec_.cellCount()));
}

const JacobianCell& JacobianGrid::cell(int i, int j) const {
  if (i < 0 || i >= spec_.n1 || j < 0 || j >= spec_.n2) {
    throw std::out_of_range("JacobianGrid::cell: " + cellName(i, j) + " is outside the " + std::to_string(spec_.n1) +
                            " x " + std::to_string(spec_.n2) + " grid");
  }
  return cells_[static_cast<std::size_t>(spec_.index(i, j))];
}

void JacobianGrid::setCell(int i, int j, const JacobianCell& cell) {
  if (i < 0 || i >= spec_.n1 || j < 0 || j >= spec_.n2) {
    throw std::out_of_range("JacobianGrid::setCell: " + cellName(i, j) + " is outside the " + std::to_string(spec_.n1) +
                            " x " + std::to_string(spec_.n2) + " grid");
  }
  if (cell.valid && !cell.J.allFinite()) {
    throw std::invalid_argument("JacobianGrid::setCell: cell " + cellName(i, j) + " is valid but its J is not finite");
  }
  if (cell.samples < 0 || cell.online_updates < 0) {
    throw std::invalid_argument("JacobianGrid::setCell: cell " + cellName(i, j) +
                                " has negative samples or online_updates");
  }
  cells_[static_cast<std::size_t>(spec_.index(i, j))] = cell;
}

int JacobianGrid::validCellCount() const {
  return static_cast<int>(std::count_if(cells_.begin(), cells_.end(), [](const JacobianCell& c) { return c.valid; }));
}

Eigen::Vector2i JacobianGrid::nearestNode(const Eigen::Vector2d& q) const {
  if (!q.allFinite()) throw std::invalid_argument("JacobianGrid::nearestNode: q is not finite");
  const Eigen::Vector2d s = spec_.step();
  const Eigen::Vector2d qc = q.cwiseMax(spec_.q_min).cwiseMin(spec_.q_max);
  const int i = static_cast<int>(std::lround((qc[0] - spec_.q_min[0]) / s[0]));
  const int j = static_cast<int>(std::lround((qc[1] - spec_.q_min[1]) / s[1]));
  return {std::min(std::max(i, 0), spec_.n1 - 1), std::min(std::max(j, 0), spec_.n2 - 1)};
}

JacobianLookup JacobianGrid::lookup(const Eigen::Vector2d& q) const {
  if (!q.allFinite()) throw std::invalid_argument("JacobianGrid::lookup: q is not finite");
  JacobianLookup out;
  const Eigen::Vector2d qc = q.cwiseMax(spec_.q_min).cwiseMin(spec_.q_max);
  out.clamped = (qc.array() != q.array()).any();

  const Eigen::Vector2d s = spec_.step();
  int i0 = 0, j0 = 0;
  double t = 0.0, u = 0.0;
  locate(qc[0], spec_.q_min[0], s[0], spec_.n1, i0, t);
  locate(qc[1], spec_.q_min[1], s[1], spec_.n2, j0, u);

  const int ci[4] = {i0, i0 + 1, i0, i0 + 1};
  const int cj[4] = {j0, j0, j0 + 1, j0 + 1};
  const double w[4] = {(1.0 - t) * (1.0 - u), t * (1.0 - u), (1.0 - t) * u, t * u};
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  double weight = 0.0;
  bool missing = false;
  for (int k = 0; k < 4; ++k) {
    if (w[k] == 0.0) continue;
    const JacobianCell& c = cells_[static_cast<std::size_t>(spec_.index(ci[k], cj[k]))];
    if (!c.valid) {
      missing = true;
      continue;
    }
    sum += w[k] * c.J;
    weight += w[k];
  }
  if (!missing) {
    // The weights of the non-skipped nodes sum to 1 up to rounding; not dividing keeps a node's J exact.
    out.J = sum;
    out.valid = true;
    out.interpolated = true;
    return out;
  }
  out.fallback = true;
  if (weight > 0.0) {
    out.J = sum / weight;
    out.valid = true;
    return out;
  }
  // None of the surrounding nodes is valid: the valid cell nearest in joint space.
  double best = std::numeric_limits<double>::infinity();
  const JacobianCell* nearest = nullptr;
  for (int i = 0; i < spec_.n1; ++i) {
    for (int j = 0; j < spec_.n2; ++j) {
      const JacobianCell& c = cells_[static_cast<std::size_t>(spec_.index(i, j))];
      if (!c.valid) continue;
      const double d = (Eigen::Vector2d(spec_.q_min[0] + i * s[0], spec_.q_min[1] + j * s[1]) - qc).squaredNorm();
      if (d < best) {
        best = d;
        nearest = &c;
      }
    }
  }
  if (nearest != nullptr) {
    out.J = nearest->J;
    out.valid = true;
  }
  return out;
}

}  // namespace jacobian
}  // namespace visual_collision_learning
