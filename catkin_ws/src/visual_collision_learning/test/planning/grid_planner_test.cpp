#include "visual_collision_learning/planning/grid_planner.h"

#include "visual_collision_learning/planning/config_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <vector>

namespace planning = visual_collision_learning::planning;
using planning::Action;

namespace {

/// 100 x 100 px in 5 x 5 cells of 20 px.
planning::ImageGrid fiveByFive() {
  planning::ImageGrid g;
  g.x_min = 0;
  g.x_max = 100;
  g.y_min = 0;
  g.y_max = 100;
  g.m1 = 5;
  g.m2 = 5;
  return g;
}

/// -(1 - gamma^d) / (1 - gamma): d steps of -1 before the target.
double valueAt(int d, double gamma = 0.9) { return -(1.0 - std::pow(gamma, d)) / (1.0 - gamma); }

/// The cells the greedy policy visits from `start` until the target or a dead end (at most 100 steps).
std::vector<int> path(const planning::GridPlanner& p, int start) {
  std::vector<int> cells{start};
  for (int k = 0; k < 100; ++k) {
    const std::optional<Action> a = p.greedy(cells.back());
    if (!a) break;
    cells.push_back(*planning::neighbour(p.grid(), cells.back(), *a));
  }
  return cells;
}

/// side x side px in 1 px cells.
planning::ImageGrid square(int side) {
  planning::ImageGrid g;
  g.x_min = g.y_min = 0;
  g.x_max = g.y_max = side;
  g.m1 = g.m2 = side;
  return g;
}

constexpr int kNever = INT_MAX;

/// The fewest unblocked steps from every cell to the target (kNever: none), relaxed to a fixed point over the
/// planner's own blocked() and neighbour(), so sharing nothing with solve()'s search.
std::vector<int> stepsToTarget(const planning::GridPlanner& p) {
  std::vector<int> d(static_cast<std::size_t>(p.grid().cellCount()), kNever);
  d[static_cast<std::size_t>(*p.target())] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int c = 0; c < p.grid().cellCount(); ++c) {
      for (int a = 0; a < planning::kActionCount; ++a) {
        const std::optional<int> to = planning::neighbour(p.grid(), c, static_cast<Action>(a));
        if (!to || p.blocked(c, static_cast<Action>(a)) || d[static_cast<std::size_t>(*to)] == kNever) continue;
        if (d[static_cast<std::size_t>(*to)] + 1 < d[static_cast<std::size_t>(c)]) {
          d[static_cast<std::size_t>(c)] = d[static_cast<std::size_t>(*to)] + 1;
          changed = true;
        }
      }
    }
  }
  return d;
}

/// A wall between (i - 1, j) and (i, j), blocked both ways.
void wallLeftOf(planning::GridPlanner& p, int i, int j) {
  p.block(p.grid().index(i - 1, j), Action::kRight);
  p.block(p.grid().index(i, j), Action::kLeft);
}

/// A wall between (i, j - 1) and (i, j), blocked both ways.
void wallAbove(planning::GridPlanner& p, int i, int j) {
  p.block(p.grid().index(i, j - 1), Action::kDown);
  p.block(p.grid().index(i, j), Action::kUp);
}

}  // namespace

TEST(ImageGrid, CellsCentresAndTheBorder) {
  const planning::ImageGrid g = fiveByFive();
  EXPECT_EQ(g.cellOf({0, 0}), 0);
  EXPECT_EQ(g.cellOf({19.99, 0}), 0);
  EXPECT_EQ(g.cellOf({20, 0}), 1);
  EXPECT_EQ(g.cellOf({100, 100}), 24);  // the far edge belongs to the last cell
  EXPECT_EQ(g.cellOf({45, 65}), 2 + 5 * 3);
  EXPECT_FALSE(g.cellOf({-0.1, 50}).has_value());
  EXPECT_FALSE(g.cellOf({50, std::nan("")}).has_value());
  EXPECT_EQ(g.centre(2 + 5 * 3), Eigen::Vector2d(50, 70));
  EXPECT_EQ(planning::neighbour(g, 0, Action::kUp), std::nullopt);
  EXPECT_EQ(planning::neighbour(g, 0, Action::kRight), 1);
  EXPECT_EQ(planning::neighbour(g, 0, Action::kDown), 5);
  EXPECT_EQ(planning::neighbour(g, 24, Action::kLeft), 23);
  EXPECT_EQ(planning::neighbour(g, 24, Action::kDown), std::nullopt);
  EXPECT_EQ(planning::toString(Action::kLeft), "left");
}

TEST(ImageGrid, OverTheBodyPositionsSeenWhileLearning) {
  const planning::ImageGrid g =
      planning::gridOverPositions({{141.3, 100}, {389.1, 77.8}, {200, 266.6}, {std::nan(""), 1e6}}, 10, 10, 5.0);
  EXPECT_DOUBLE_EQ(g.x_min, 136.3);
  EXPECT_DOUBLE_EQ(g.x_max, 394.1);
  EXPECT_DOUBLE_EQ(g.y_min, 72.8);
  EXPECT_DOUBLE_EQ(g.y_max, 271.6);
  EXPECT_EQ(g.cellCount(), 100);
  try {
    planning::gridOverPositions({{10, 10}, {10, 50}}, 10, 10);  // one x only
    FAIL() << "no exception";
  } catch (const planning::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "planning.grid.x_max");
  }
  EXPECT_THROW(planning::gridOverPositions({}, 10, 10), planning::ConfigError);
}

TEST(GridPlanner, ValuesAreTheDiscountedStepsToTheTarget) {
  planning::GridPlanner p(fiveByFive());
  p.setTarget(12);  // the centre
  EXPECT_GT(p.solve(), 1);
  EXPECT_DOUBLE_EQ(p.value(12), 0.0);
  for (int c = 0; c < 25; ++c) {
    const int d = std::abs(c % 5 - 2) + std::abs(c / 5 - 2);  // Manhattan distance
    EXPECT_NEAR(p.value(c), valueAt(d), 1e-8) << "cell " << c;
    EXPECT_TRUE(p.reachable(c));
  }
  EXPECT_NEAR(p.q(0, Action::kRight), -1.0 + 0.9 * valueAt(3), 1e-8);  // Eq. 8
  EXPECT_NEAR(p.q(0, Action::kUp), -1.0 + 0.9 * valueAt(4), 1e-8);     // off the grid: it stays
  EXPECT_EQ(p.greedy(12), std::nullopt);
  EXPECT_EQ(path(p, 0), (std::vector<int>{0, 5, 10, 11, 12}));  // ties: down before right
}

TEST(GridPlanner, AnotherDiscountFromTheNextSolveOnAndABadOneRefused) {
  planning::GridPlanner p(fiveByFive());
  p.setTarget(12);
  p.solve();
  planning::ValueIterationConfig c;
  c.gamma = 0.5;
  p.setConfig(c);  // a live gamma (planner/live)
  p.solve();
  EXPECT_NEAR(p.value(13), -1.0, 1e-9);         // one step: -1 whatever gamma
  EXPECT_NEAR(p.value(14), -1.0 - 0.5, 1e-9);   // two: -(1 + gamma)
  c.gamma = 1.0;
  EXPECT_THROW(p.setConfig(c), visual_collision_learning::ConfigError);
  EXPECT_DOUBLE_EQ(p.config().gamma, 0.5);  // refused: the old one stays
}

TEST(GridPlanner, ABlockedTransitionIsRoutedAround) {
  planning::GridPlanner p(fiveByFive());
  p.setTarget(14);  // (4, 2)
  p.solve();
  EXPECT_EQ(path(p, 10), (std::vector<int>{10, 11, 12, 13, 14}));  // straight right along row 2
  // The obstacle: (2, 2) -> right stays (Eq. 6), learnt at a contact, and the plan goes around it.
  EXPECT_TRUE(p.block(12, Action::kRight));
  EXPECT_FALSE(p.block(12, Action::kRight));
  EXPECT_EQ(p.blockedCount(), 1u);
  EXPECT_TRUE(p.blocked(12, Action::kRight));
  p.solve();
  const std::vector<int> around = path(p, 10);
  EXPECT_EQ(around.front(), 10);
  EXPECT_EQ(around.back(), 14);
  EXPECT_EQ(around.size(), 7u);  // two steps longer
  for (std::size_t k = 0; k + 1 < around.size(); ++k) EXPECT_FALSE(around[k] == 12 && around[k + 1] == 13);
  EXPECT_NEAR(p.value(10), valueAt(6), 1e-8);
  ASSERT_EQ(p.blockedTransitions().size(), 1u);
  EXPECT_EQ(p.blockedTransitions()[0], std::make_pair(12, Action::kRight));
}

TEST(GridPlanner, AnEnclosedTargetIsUnreachableAndHasNoGreedyAction) {
  planning::GridPlanner p(fiveByFive());
  p.setTarget(12);
  // Every way into the centre blocked.
  p.block(7, Action::kDown);
  p.block(17, Action::kUp);
  p.block(11, Action::kRight);
  p.block(13, Action::kLeft);
  p.solve();
  for (int c : {0, 7, 11, 24}) {
    EXPECT_FALSE(p.reachable(c)) << c;
    EXPECT_EQ(p.greedy(c), std::nullopt) << c;
    EXPECT_NEAR(p.value(c), -10.0, 1e-6) << c;  // never arriving: -1 / (1 - gamma)
  }
  EXPECT_TRUE(p.reachable(12));
}

TEST(GridPlanner, BadInputIsRefusedWithItsName) {
  planning::ImageGrid g = fiveByFive();
  g.x_max = g.x_min;
  try {
    planning::GridPlanner p(g);
    FAIL() << "no exception";
  } catch (const planning::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "planning.grid.x_max");
  }
  planning::ValueIterationConfig c;
  c.gamma = 1.0;
  try {
    planning::GridPlanner p(fiveByFive(), c);
    FAIL() << "no exception";
  } catch (const planning::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "planning.value_iteration.gamma");
  }
  planning::GridPlanner p(fiveByFive());
  EXPECT_THROW(p.solve(), std::logic_error);  // no target
  EXPECT_THROW(p.setTarget(25), std::out_of_range);
  EXPECT_THROW(p.block(-1, Action::kUp), std::out_of_range);
}

TEST(GridPlanner, ConvergesInTwoSweepsOnAFreeGridAndBehindAWall) {
  planning::GridPlanner p(square(50));
  p.setTarget(0);  // the top-left corner, the farthest cell 98 steps away
  const int free_sweeps = p.solve();
  EXPECT_GE(free_sweeps, 2);  // the first one moves every value
  EXPECT_LE(free_sweeps, 3);
  EXPECT_NEAR(p.value(p.grid().index(49, 49)), valueAt(98), 1e-9);
  // A wall down the middle with a gap at the bottom: the top-right corner is 49 down, 49 left and 49 up away.
  for (int j = 0; j < 49; ++j) wallLeftOf(p, 25, j);
  const int wall_sweeps = p.solve();
  EXPECT_GE(wall_sweeps, 2);
  EXPECT_LE(wall_sweeps, 3);
  EXPECT_NEAR(p.value(p.grid().index(49, 0)), valueAt(147), 1e-9);
  EXPECT_NEAR(p.value(p.grid().index(24, 0)), valueAt(24), 1e-9);  // this side of the wall: straight left
}

TEST(GridPlanner, ValuesAreTheClosedFormOfTheStepsThroughAMaze) {
  planning::ValueIterationConfig config;
  config.gamma = 0.95;
  config.tolerance = 1e-12;
  planning::GridPlanner p(square(20), config);
  p.setTarget(p.grid().index(12, 3));
  // Three walls across, gaps at alternate ends: a serpentine.
  for (int j = 0; j < 20; ++j) {
    if (j != 19) wallLeftOf(p, 5, j);
    if (j != 0) wallLeftOf(p, 10, j);
    if (j != 19) wallLeftOf(p, 15, j);
  }
  // A cage whose way out is blocked and whose way in is not: its 3 x 3 cells can never arrive.
  for (int k = 16; k <= 18; ++k) {
    p.block(p.grid().index(k, 8), Action::kUp);
    p.block(p.grid().index(k, 10), Action::kDown);
    p.block(p.grid().index(16, k - 8), Action::kLeft);
    p.block(p.grid().index(18, k - 8), Action::kRight);
  }
  // A one-way room: in blocked, out open, so its cells arrive but nothing passes through it.
  for (int k = 1; k <= 3; ++k) {
    p.block(p.grid().index(k, 13), Action::kDown);
    p.block(p.grid().index(k, 17), Action::kUp);
    p.block(p.grid().index(0, k + 13), Action::kRight);
    p.block(p.grid().index(4, k + 13), Action::kLeft);
  }
  const int sweeps = p.solve();
  EXPECT_LE(sweeps, 3);
  const std::vector<int> d = stepsToTarget(p);
  const double never = -1.0 / (1.0 - config.gamma);  // valueAt(d) as d -> infinity
  int unreachable = 0, longest_detour = 0;
  for (int c = 0; c < p.grid().cellCount(); ++c) {
    const int steps = d[static_cast<std::size_t>(c)];
    if (steps == kNever) {
      ++unreachable;
      EXPECT_FALSE(p.reachable(c)) << "cell " << c;
      EXPECT_EQ(p.greedy(c), std::nullopt) << "cell " << c;
      EXPECT_NEAR(p.value(c), never, 1e-9) << "cell " << c;
    } else {
      EXPECT_TRUE(p.reachable(c)) << "cell " << c;
      EXPECT_NEAR(p.value(c), valueAt(steps, config.gamma), 1e-10) << "cell " << c << ", " << steps << " steps";
      longest_detour = std::max(longest_detour, steps - std::abs(c % 20 - 12) - std::abs(c / 20 - 3));
    }
  }
  EXPECT_EQ(unreachable, 9);  // the cage, and only the cage
  EXPECT_GE(longest_detour, 30) << "the maze makes no real detour";
  EXPECT_TRUE(p.reachable(p.grid().index(2, 15)));  // inside the one-way room
}

TEST(GridPlanner, SolvingAgainIsSolvingAfresh) {
  planning::GridPlanner p(square(12));
  p.setTarget(p.grid().index(6, 6));
  p.solve();
  std::vector<double> before;
  for (int c = 0; c < 144; ++c) before.push_back(p.value(c));
  ASSERT_TRUE(p.reachable(0));
  // A box round the top-left 3 x 3 cells, shut both ways, and a wall beside the target.
  for (int k = 0; k < 3; ++k) {
    wallLeftOf(p, 3, k);
    wallAbove(p, k, 3);
  }
  for (int j = 2; j < 10; ++j) wallLeftOf(p, 7, j);
  const int sweeps = p.solve();

  planning::GridPlanner fresh(square(12));
  fresh.setTarget(p.grid().index(6, 6));
  for (const auto& [cell, action] : p.blockedTransitions()) fresh.block(cell, action);
  EXPECT_EQ(fresh.solve(), sweeps);
  int moved = 0;
  for (int c = 0; c < 144; ++c) {
    EXPECT_DOUBLE_EQ(p.value(c), fresh.value(c)) << "cell " << c;
    EXPECT_EQ(p.reachable(c), fresh.reachable(c)) << "cell " << c;
    if (p.value(c) != before[static_cast<std::size_t>(c)]) ++moved;
  }
  EXPECT_FALSE(p.reachable(0));  // inside the box now
  EXPECT_GT(moved, 20) << "the blocks changed too little for this to test anything";

  // And a new target: nothing of the old one stays.
  p.setTarget(p.grid().index(11, 0));
  p.solve();
  planning::GridPlanner other(square(12));
  other.setTarget(p.grid().index(11, 0));
  for (const auto& [cell, action] : p.blockedTransitions()) other.block(cell, action);
  other.solve();
  for (int c = 0; c < 144; ++c) {
    EXPECT_DOUBLE_EQ(p.value(c), other.value(c)) << "cell " << c;
    EXPECT_EQ(p.reachable(c), other.reachable(c)) << "cell " << c;
  }
}

TEST(GridPlanner, TooFewSweepsIsAnErrorNotAnAnswer) {
  planning::ValueIterationConfig config;
  config.max_iterations = 1;
  planning::GridPlanner p(fiveByFive(), config);
  p.setTarget(12);
  EXPECT_THROW(p.solve(), std::runtime_error);  // the first sweep moves every value: nothing confirmed yet
  config.max_iterations = 2;
  planning::GridPlanner q(fiveByFive(), config);
  q.setTarget(12);
  EXPECT_EQ(q.solve(), 2);
  // No cell can reach an enclosed target: they all start at their fixed point, and one sweep confirms it.
  p.block(7, Action::kDown);
  p.block(17, Action::kUp);
  p.block(11, Action::kRight);
  p.block(13, Action::kLeft);
  EXPECT_EQ(p.solve(), 1);
  EXPECT_NEAR(p.value(0), -1.0 / (1.0 - 0.9), 1e-9);
}

TEST(GridPlanner, TheLargestGridSolvesInTwoSweeps) {
  planning::GridPlanner p(square(1024));
  p.setTarget(0);
  EXPECT_EQ(p.solve(), 2);
  EXPECT_NEAR(p.value(p.grid().index(1023, 1023)), valueAt(2046), 1e-9);
  EXPECT_NEAR(p.value(p.grid().index(3, 5)), valueAt(8), 1e-9);
  planning::ImageGrid g = square(1025);
  g.m2 = 1024;
  try {
    planning::GridPlanner too_wide(g);
    FAIL() << "no exception";
  } catch (const planning::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "planning.grid.m1");
  }
}

TEST(GridPlanner, UnblockingRestoresTheTransitionAndAStepOffTheGridIsNeverRecorded) {
  planning::ImageGrid g;
  g.x_max = g.y_max = 100;
  g.m1 = g.m2 = 5;
  planning::GridPlanner planner(g);
  planner.setTarget(g.index(4, 0));
  planner.solve();
  const double before = planner.value(g.index(0, 0));
  EXPECT_FALSE(planner.block(g.index(0, 0), planning::Action::kUp));  // off the grid: stays anyway
  EXPECT_EQ(planner.blockedCount(), 0u);
  EXPECT_TRUE(planner.block(g.index(2, 0), planning::Action::kRight));
  planner.solve();
  EXPECT_LT(planner.value(g.index(0, 0)), before);
  EXPECT_TRUE(planner.unblock(g.index(2, 0), planning::Action::kRight));
  EXPECT_FALSE(planner.unblock(g.index(2, 0), planning::Action::kRight));
  planner.solve();
  EXPECT_EQ(planner.value(g.index(0, 0)), before);
  EXPECT_EQ(planner.blockedCount(), 0u);
}
