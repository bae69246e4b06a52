#include "visual_collision_learning/planning/grid_planner.h"

#include "visual_collision_learning/planning/config_error.h"

#include <gtest/gtest.h>

#include <cmath>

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
