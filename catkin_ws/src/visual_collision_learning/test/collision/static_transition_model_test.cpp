#include "visual_collision_learning/collision/static_transition_model.h"

#include <gtest/gtest.h>

#include <limits>

namespace collision = visual_collision_learning::collision;

TEST(StaticTransitionModel, PredictsEq6WhateverTheCommand) {
  const collision::StaticTransitionModel model;
  EXPECT_EQ(model.name(), "static");
  collision::Transition t;
  t.x = Eigen::Vector2d(12.5, -3.25);
  t.q = Eigen::Vector2d(0.3, 1.2);
  t.dq = Eigen::Vector2d(0.5, -0.7);
  const Eigen::Vector2d p = model.predict(t);
  EXPECT_EQ(p.x(), 12.5);
  EXPECT_EQ(p.y(), -3.25);
}

TEST(StaticTransitionModel, RejectsANonFiniteTransition) {
  const collision::StaticTransitionModel model;
  collision::Transition t;
  t.x = Eigen::Vector2d(1, 2);
  t.q = Eigen::Vector2d(0, 0);
  t.dq = Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0);
  EXPECT_THROW(model.predict(t), std::invalid_argument);
}
