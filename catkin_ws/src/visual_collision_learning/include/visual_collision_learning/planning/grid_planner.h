#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace visual_collision_learning {
namespace planning {

/// The states of the paper's §3.4: an m1 x m2 grid over a rectangle of image coordinates [px] (x right, y down).
/// Cell (i, j) spans x in [x_min + i w, x_min + (i + 1) w), y likewise, w = (x_max - x_min) / m1; index i + m1 j.
struct ImageGrid {
  double x_min = 0, x_max = 640, y_min = 0, y_max = 480;  ///< [px], x_min < x_max, y_min < y_max, finite
  int m1 = 10;  ///< columns (along x), in [2, 1024]
  int m2 = 10;  ///< rows (along y), in [2, 1024]

  /// Throws ConfigError naming the first field out of range ("planning.grid.<field>").
  void validate() const;
  int cellCount() const { return m1 * m2; }
  int index(int i, int j) const { return i + m1 * j; }
  /// The cell holding `px`; std::nullopt outside the rectangle or for a non-finite point (x_max, y_max included
  /// in the last cells).
  std::optional<int> cellOf(const Eigen::Vector2d& px) const;
  Eigen::Vector2d centre(int cell) const;  ///< [px]
  Eigen::Vector2d cellSize() const { return {(x_max - x_min) / m1, (y_max - y_min) / m2}; }
};

/// The grid over the extent of the body positions seen while learning (the paper's camera gave
/// 141.3 <= x <= 389.1, 77.8 <= y <= 266.6 px), widened by margin_px [>= 0] on every side; non-finite positions are
/// skipped. @throws ConfigError ("planning.grid.x_max" / "y_max") when fewer than two distinct x or y remain.
ImageGrid gridOverPositions(const std::vector<Eigen::Vector2d>& positions, int m1, int m2, double margin_px = 0.0);

/// The four actions of the paper: to the neighbour cell up (-y), down (+y), left (-x) or right (+x).
enum class Action { kUp = 0, kDown = 1, kLeft = 2, kRight = 3 };
constexpr int kActionCount = 4;
/// "up", "down", "left", "right".
std::string toString(Action action);

/// The neighbour of `cell` in direction `action`; std::nullopt at the grid's border.
std::optional<int> neighbour(const ImageGrid& grid, int cell, Action action);

/// Value iteration's parameters.
struct ValueIterationConfig {
  double gamma = 0.9;         ///< discount, in (0, 1)
  double tolerance = 1e-9;    ///< stop when no value changes by more than this, in (0, 1)
  int max_iterations = 100000;  ///< in [1, 1e7]

  /// Throws ConfigError naming the first field out of range ("planning.value_iteration.<field>").
  void validate() const;
};

/// Value iteration on the image grid (paper Eq. 7-8): deterministic transitions to the neighbour cell, reward 0 at
/// the target and -1 elsewhere, the target absorbing, so V(s) = -(1 - gamma^d) / (1 - gamma) for a cell d steps away.
/// A transition found blocked is switched to the static model (Eq. 6: the arm stays), and so is a step off the grid;
/// solving again routes around what is blocked. Not thread-safe.
class GridPlanner {
 public:
  /// @throws ConfigError when the grid or the config is out of range.
  GridPlanner(const ImageGrid& grid, const ValueIterationConfig& config = ValueIterationConfig());

  /// @throws std::out_of_range for a cell outside the grid.
  void setTarget(int cell);
  std::optional<int> target() const { return target_; }
  /// From now on (cell, action) leaves the state as it is. Returns false when it already did (a step off the grid
  /// always does, and is not recorded). @throws std::out_of_range for a cell outside the grid.
  bool block(int cell, Action action);
  /// (cell, action) leads to its neighbour again. Returns false when it was not blocked. Values are stale until the
  /// next solve(). @throws std::out_of_range for a cell outside the grid.
  bool unblock(int cell, Action action);
  bool blocked(int cell, Action action) const;
  std::size_t blockedCount() const { return blocked_count_; }
  /// The blocked transitions, as (cell, action) pairs in cell order.
  std::vector<std::pair<int, Action>> blockedTransitions() const;

  /// Value iteration to convergence, in place (Gauss-Seidel): \f[ V(s) \leftarrow \max_a [R(s) + \gamma V(s'_a)] \f]
  /// for every cell but the target, until a sweep changes no value by more than the tolerance. It starts from
  /// V = -1 / (1 - gamma), the value of staying for ever, which is below V* everywhere, and the first sweep takes the
  /// cells in breadth-first order back from the target over the transitions unblocked now (the cells that cannot
  /// reach it last): every cell then follows a neighbour already exact, so that sweep is exact, whatever is blocked,
  /// and the next (red-black order) confirms it. Redoes all its work on every call.
  /// @return the sweeps it took: 2 (1 when no cell can reach the target), more only for a tolerance below the
  /// rounding of -1 / (1 - gamma). @throws std::logic_error without a target; std::runtime_error when it does not
  /// converge within max_iterations.
  int solve();
  double value(int cell) const { return value_.at(static_cast<std::size_t>(cell)); }
  /// Q(s, a) = R(s) + gamma V(s'), with Q = 0 at the target (Eq. 8).
  double q(int cell, Action action) const;
  /// The action of highest Q (ties: up, down, left, right); std::nullopt at the target and where no action leads
  /// closer to it (the target cannot be reached from the cell).
  std::optional<Action> greedy(int cell) const;
  /// Whether some path of unblocked transitions leads from `cell` to the target (as of the last solve()).
  bool reachable(int cell) const;

  const ImageGrid& grid() const { return grid_; }
  const ValueIterationConfig& config() const { return config_; }
  /// Another discount or tolerance from the next solve() on (values are stale until then). @throws ConfigError.
  void setConfig(const ValueIterationConfig& config);

 private:
  int next(int cell, Action action) const;
  void checkCell(int cell, const char* what) const;

  ImageGrid grid_;
  ValueIterationConfig config_;
  std::optional<int> target_;
  std::vector<std::array<bool, kActionCount>> blocked_;
  std::size_t blocked_count_ = 0;
  /// Bit a set where action a moves to the neighbour (inside the grid, not blocked): blocked_ and the border in the
  /// one byte the sweeps read.
  std::vector<std::uint8_t> moves_;
  std::vector<double> value_;
  std::vector<std::uint8_t> reachable_;  ///< by a breadth-first search back from the target, in solve()
  std::vector<int> order_;  ///< solve()'s breadth-first queue, the first sweep's order; kept to reuse its memory
};

}  // namespace planning
}  // namespace visual_collision_learning
