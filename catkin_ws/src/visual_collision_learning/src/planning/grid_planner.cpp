#include "visual_collision_learning/planning/grid_planner.h"

#include "visual_collision_learning/planning/config_error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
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
  if (m1 < 2 || m1 > 1024) throw ConfigError(p + "m1", mustBe("in [2, 1024]", m1));
  if (m2 < 2 || m2 > 1024) throw ConfigError(p + "m2", mustBe("in [2, 1024]", m2));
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

namespace {

constexpr std::uint8_t bit(Action action) { return static_cast<std::uint8_t>(1u << static_cast<unsigned>(action)); }

/// Index step of each action on a grid m1 cells wide, in Action's order.
std::array<int, kActionCount> steps(int m1) { return {-m1, m1, -1, 1}; }

}  // namespace

void GridPlanner::setConfig(const ValueIterationConfig& config) {
  config.validate();
  config_ = config;
}

GridPlanner::GridPlanner(const ImageGrid& grid, const ValueIterationConfig& config) : grid_(grid), config_(config) {
  grid_.validate();
  config_.validate();
  const auto n = static_cast<std::size_t>(grid_.cellCount());
  blocked_.assign(n, {false, false, false, false});
  moves_.resize(n);
  for (int c = 0; c < grid_.cellCount(); ++c) {
    std::uint8_t m = 0;
    for (int a = 0; a < kActionCount; ++a) {
      if (neighbour(grid_, c, static_cast<Action>(a))) m |= bit(static_cast<Action>(a));
    }
    moves_[static_cast<std::size_t>(c)] = m;
  }
  value_.assign(n, 0.0);
  reachable_.assign(n, 0);
  order_.reserve(n);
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
  if (b || !neighbour(grid_, cell, action)) return false;  // a step off the grid stays anyway
  b = true;
  moves_[static_cast<std::size_t>(cell)] &= static_cast<std::uint8_t>(~bit(action));
  ++blocked_count_;
  return true;
}

bool GridPlanner::unblock(int cell, Action action) {
  checkCell(cell, "unblock");
  bool& b = blocked_[static_cast<std::size_t>(cell)][static_cast<std::size_t>(action)];
  if (!b) return false;
  b = false;
  moves_[static_cast<std::size_t>(cell)] |= bit(action);
  --blocked_count_;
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
  // Eq. 6: a blocked transition or a step off the grid stays.
  if (!(moves_[static_cast<std::size_t>(cell)] & bit(action))) return cell;
  return cell + steps(grid_.m1)[static_cast<std::size_t>(action)];
}

int GridPlanner::solve() {
  if (!target_) throw std::logic_error("GridPlanner::solve: no target set");
  const int n = grid_.cellCount(), m1 = grid_.m1, target = *target_;
  const double gamma = config_.gamma;
  // Below V* everywhere, so every backup can only raise a value towards V*, and one that follows a neighbour already
  // exact is exact.
  std::fill(value_.begin(), value_.end(), -1.0 / (1.0 - gamma));
  value_[static_cast<std::size_t>(target)] = 0.0;  // absorbing, never backed up
  double* const v = value_.data();
  const std::uint8_t* const moves = moves_.data();
  std::uint8_t* const reached = reachable_.data();
  // One Bellman backup in place, V(c) = -1 + gamma max_a V(s'_a) with s'_a = c where action a stays; returns |change|.
  const auto backup = [v, moves, m1, gamma](int c) {
    const std::uint8_t m = moves[c];
    const double up = v[m & bit(Action::kUp) ? c - m1 : c];
    const double down = v[m & bit(Action::kDown) ? c + m1 : c];
    const double left = v[m & bit(Action::kLeft) ? c - 1 : c];
    const double right = v[m & bit(Action::kRight) ? c + 1 : c];
    const double backed_up = -1.0 + gamma * std::max(std::max(up, down), std::max(left, right));
    const double change = std::abs(backed_up - v[c]);
    v[c] = backed_up;
    return change;
  };

  // Sweep 1 backs the cells up in the order a breadth-first search back from the target (over the transitions
  // unblocked now) reaches them: a cell d steps away comes after all those d - 1 away, one of which it steps to.
  // The search is also what reachable() answers from, exactly: the values' gap to "never" shrinks as gamma^d.
  const std::array<int, kActionCount> step = steps(m1);
  std::fill(reachable_.begin(), reachable_.end(), 0);
  order_.clear();
  order_.push_back(target);
  reached[target] = 1;
  for (std::size_t head = 0; head < order_.size(); ++head) {
    const int to = order_[head];
    for (int a = 0; a < kActionCount; ++a) {
      // The only cell that action a can bring to `to`. When `to` is on the border this index is off the grid or
      // on the far side of it, where bit a is clear.
      const int from = to - step[static_cast<std::size_t>(a)];
      if (from < 0 || from >= n || reached[from] || !(moves[from] & bit(static_cast<Action>(a)))) continue;
      reached[from] = 1;
      order_.push_back(from);
    }
  }
  // A pass of its own: backups inside the search made solve() 1.4x slower on 1024 x 1024, the search's branches
  // keeping the value loads (a row apart, cache misses) from overlapping as they do here.
  double change = 0;
  for (std::size_t k = 1; k < order_.size(); ++k) change = std::max(change, backup(order_[k]));
  // Then the cells that never arrive: each steps only to such cells or stays, so each is at its fixed point
  // -1 / (1 - gamma) already, up to rounding.
  if (order_.size() < static_cast<std::size_t>(n)) {
    for (int c = 0; c < n; ++c) {
      if (!reached[c]) change = std::max(change, backup(c));
    }
  }

  // Every value is exact now (or within rounding), so later sweeps only confirm. They go red-black, first the cells
  // of even i + j, then the odd ones, whose neighbours are all of the other colour: no backup waits for the one just
  // before, as in memory order through the left neighbour, which made the confirming sweep several times slower.
  const int m2 = grid_.m2;
  int sweep = 1;
  while (change > config_.tolerance) {
    if (++sweep > config_.max_iterations) {
      throw std::runtime_error("GridPlanner::solve: no convergence within " + std::to_string(config_.max_iterations) +
                               " sweeps (tolerance " + std::to_string(config_.tolerance) + ")");
    }
    change = 0;
    for (int colour = 0; colour < 2; ++colour) {
      for (int j = 0; j < m2; ++j) {
        for (int c = m1 * j + (j + colour) % 2; c < m1 * (j + 1); c += 2) {
          if (c != target) change = std::max(change, backup(c));
        }
      }
    }
  }
  return sweep;
}

double GridPlanner::q(int cell, Action action) const {
  checkCell(cell, "q");
  if (target_ && cell == *target_) return 0.0;
  return -1.0 + config_.gamma * value_[static_cast<std::size_t>(next(cell, action))];
}

bool GridPlanner::reachable(int cell) const {
  checkCell(cell, "reachable");
  return reachable_[static_cast<std::size_t>(cell)] != 0;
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
