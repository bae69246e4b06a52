#include "visual_collision_learning/planning/grid_planner.h"

#include "visual_collision_learning/planning/config_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace visual_collision_learning {
namespace planning {

void ImageGrid::validate() const {
  const std::string p = "planning.grid.";
  if (!std::isfinite(x_min) || !std::isfinite(x_max) || !(x_min < x_max)) {
    throw ConfigError(p + "x_max", "must be finite and above x_min = " + std::to_string(x_min) + ", got " + std::to_string(x_max));
  }
  if (!std::isfinite(y_min) || !std::isfinite(y_max) || !(y_min < y_max)) {
    throw ConfigError(p + "y_max", "must be finite and above y_min = " + std::to_string(y_min) + ", got " + std::to_string(y_max));
  }
  if (m1 < 2 || m1 > 1000) throw ConfigError(p + "m1", mustBe("in [2, 1000]", m1));
  if (m2 < 2 || m2 > 1000) throw ConfigError(p + "m2", mustBe("in [2, 1000]", m2));
}

std::optional<int> ImageGrid::cellOf(const Eigen::Vector2d& px) const {
  if (!px.allFinite() || px.x() < x_min || px.x() > x_max || px.y() < y_min || px.y() > y_max) return std::nullopt;
  const Eigen::Vector2d size = cellSize();
  const int i = std::min(m1 - 1, static_cast<int>((px.x() - x_min) / size.x()));
  const int j = std::min(m2 - 1, static_cast<int>((px.y() - y_min) / size.y()));
  return index(i, j);
}

Eigen::Vector2d ImageGrid::centre(int cell) const {
  const Eigen::Vector2d size = cellSize();
  return {x_min + (cell % m1 + 0.5) * size.x(), y_min + (cell / m1 + 0.5) * size.y()};
}

ImageGrid gridOverPositions(const std::vector<Eigen::Vector2d>& positions, int m1, int m2, double margin_px) {
  if (!(margin_px >= 0 && std::isfinite(margin_px))) throw ConfigError("planning.grid.margin_px", mustBe(">= 0", margin_px));
  ImageGrid g;
  g.x_min = g.y_min = std::numeric_limits<double>::infinity();
  g.x_max = g.y_max = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& p : positions) {
    if (!p.allFinite()) continue;
    g.x_min = std::min(g.x_min, p.x() - margin_px);
    g.x_max = std::max(g.x_max, p.x() + margin_px);
    g.y_min = std::min(g.y_min, p.y() - margin_px);
    g.y_max = std::max(g.y_max, p.y() + margin_px);
  }
  g.m1 = m1;
  g.m2 = m2;
  g.validate();
  return g;
}

std::string toString(Action action) {
  switch (action) {
    case Action::kUp:
      return "up";
    case Action::kDown:
      return "down";
    case Action::kLeft:
      return "left";
    case Action::kRight:
      return "right";
  }
  return "unknown";
}

std::optional<int> neighbour(const ImageGrid& grid, int cell, Action action) {
  const int i = cell % grid.m1, j = cell / grid.m1;
  switch (action) {
    case Action::kUp:
      return j > 0 ? std::optional<int>(grid.index(i, j - 1)) : std::nullopt;
    case Action::kDown:
      return j + 1 < grid.m2 ? std::optional<int>(grid.index(i, j + 1)) : std::nullopt;
    case Action::kLeft:
      return i > 0 ? std::optional<int>(grid.index(i - 1, j)) : std::nullopt;
    case Action::kRight:
      return i + 1 < grid.m1 ? std::optional<int>(grid.index(i + 1, j)) : std::nullopt;
  }
  return std::nullopt;
}

void ValueIterationConfig::validate() const {
  const std::string p = "planning.value_iteration.";
  if (!(gamma > 0 && gamma < 1)) throw ConfigError(p + "gamma", mustBe("in (0, 1)", gamma));
  if (!(tolerance > 0 && tolerance < 1)) throw ConfigError(p + "tolerance", mustBe("in (0, 1)", tolerance));
  if (max_iterations < 1 || max_iterations > 10000000) throw ConfigError(p + "max_iterations", mustBe("in [1, 1e7]", max_iterations));
}

GridPlanner::GridPlanner(const ImageGrid& grid, const ValueIterationConfig& config) : grid_(grid), config_(config) {
  grid_.validate();
  config_.validate();
  const auto n = static_cast<std::size_t>(grid_.cellCount());
  blocked_.assign(n, {false, false, false, false});
  value_.assign(n, 0.0);
  reachable_.assign(n, false);
}

void GridPlanner::checkCell(int cell, const char* what) const {
  if (cell < 0 || cell >= grid_.cellCount()) {
    throw std::out_of_range(std::string("GridPlanner::") + what + ": cell " + std::to_string(cell) + " outside the " +
                            std::to_string(grid_.m1) + " x " + std::to_string(grid_.m2) + " grid");
  }
}

void GridPlanner::setTarget(int cell) {
  checkCell(cell, "setTarget");
  target_ = cell;
}

bool GridPlanner::block(int cell, Action action) {
  checkCell(cell, "block");
  bool& b = blocked_[static_cast<std::size_t>(cell)][static_cast<std::size_t>(action)];
  if (b) return false;
  b = true;
  ++blocked_count_;
  return true;
}

bool GridPlanner::blocked(int cell, Action action) const {
  checkCell(cell, "blocked");
  return blocked_[static_cast<std::size_t>(cell)][static_cast<std::size_t>(action)];
}

std::vector<std::pair<int, Action>> GridPlanner::blockedTransitions() const {
  std::vector<std::pair<int, Action>> out;
  for (int c = 0; c < grid_.cellCount(); ++c) {
    for (int a = 0; a < kActionCount; ++a) {
      if (blocked_[static_cast<std::size_t>(c)][static_cast<std::size_t>(a)]) out.emplace_back(c, static_cast<Action>(a));
    }
  }
  return out;
}

int GridPlanner::next(int cell, Action action) const {
  if (blocked_[static_cast<std::size_t>(cell)][static_cast<std::size_t>(action)]) return cell;  // Eq. 6: it stays
  return neighbour(grid_, cell, action).value_or(cell);
}

int GridPlanner::solve() {
  if (!target_) throw std::logic_error("GridPlanner::solve: no target set");
  std::fill(value_.begin(), value_.end(), 0.0);
  // Reachability exactly, not from the values (their gap to "never" shrinks as gamma^d).
  std::fill(reachable_.begin(), reachable_.end(), false);
  std::vector<int> frontier{*target_};
  reachable_[static_cast<std::size_t>(*target_)] = true;
  while (!frontier.empty()) {
    const int to = frontier.back();
    frontier.pop_back();
    // Only a neighbour can step into `to`: the one on the side opposite to its action.
    static constexpr std::array<Action, kActionCount> kOpposite{Action::kDown, Action::kUp, Action::kRight, Action::kLeft};
    for (int a = 0; a < kActionCount; ++a) {
      const std::optional<int> c = neighbour(grid_, to, kOpposite[static_cast<std::size_t>(a)]);
      if (!c || reachable_[static_cast<std::size_t>(*c)] || next(*c, static_cast<Action>(a)) != to) continue;
      reachable_[static_cast<std::size_t>(*c)] = true;
      frontier.push_back(*c);
    }
  }
  for (int sweep = 1; sweep <= config_.max_iterations; ++sweep) {
    double change = 0;
    for (int c = 0; c < grid_.cellCount(); ++c) {
      if (c == *target_) continue;  // absorbing, V = 0
      double best = -std::numeric_limits<double>::infinity();
      for (int a = 0; a < kActionCount; ++a) best = std::max(best, q(c, static_cast<Action>(a)));
      change = std::max(change, std::abs(best - value_[static_cast<std::size_t>(c)]));
      value_[static_cast<std::size_t>(c)] = best;
    }
    if (change <= config_.tolerance) return sweep;
  }
  throw std::runtime_error("GridPlanner::solve: no convergence within " + std::to_string(config_.max_iterations) +
                           " sweeps (tolerance " + std::to_string(config_.tolerance) + ")");
}

double GridPlanner::q(int cell, Action action) const {
  checkCell(cell, "q");
  if (target_ && cell == *target_) return 0.0;
  return -1.0 + config_.gamma * value_[static_cast<std::size_t>(next(cell, action))];
}

bool GridPlanner::reachable(int cell) const {
  checkCell(cell, "reachable");
  return reachable_[static_cast<std::size_t>(cell)];
}

std::optional<Action> GridPlanner::greedy(int cell) const {
  checkCell(cell, "greedy");
  if (!target_ || cell == *target_ || !reachable(cell)) return std::nullopt;
  std::optional<Action> best;
  double best_q = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < kActionCount; ++a) {
    const auto action = static_cast<Action>(a);
    if (next(cell, action) == cell) continue;  // staying never leads closer
    const double v = q(cell, action);
    if (v > best_q) {
      best_q = v;
      best = action;
    }
  }
  return best;
}

}  // namespace planning
}  // namespace visual_collision_learning
