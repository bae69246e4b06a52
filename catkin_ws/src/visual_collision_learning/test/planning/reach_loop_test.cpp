#include "visual_collision_learning/planning/reach_loop.h"

#include "jacobian_fixture.h"

#include "visual_collision_learning/planning/config_error.h"

#include <gtest/gtest.h>

#include <functional>

namespace jac = visual_collision_learning::jacobian;
namespace planning = visual_collision_learning::planning;

namespace {

constexpr double kPxPerRad = 200.0;  // the camera: body = 200 q [px], J = 200 I

jac::JacobianGrid uniformJacobian() {
  return planning::test::uniformJacobianGrid(kPxPerRad * Eigen::Matrix2d::Identity(), -1.0, 1.0);
}

/// 100 x 100 px in 5 x 5 cells of 20 px.
planning::ImageGrid fiveByFive() {
  planning::ImageGrid g;
  g.x_min = g.y_min = 0;
  g.x_max = g.y_max = 100;
  g.m1 = g.m2 = 5;
  return g;
}

/// An arm seen from above: the body at 200 q px. A command that would put the body inside `wall` leaves it where it
/// was and is reported blocked (the static model took over), as an arm stopped by an obstacle.
class FakeArm : public planning::ReachArm {
 public:
  FakeArm(const Eigen::Vector2d& body_px, std::function<bool(const Eigen::Vector2d&)> wall)
      : q_(body_px / kPxPerRad), wall_(std::move(wall)) {}
  planning::ReachObservation move(const Eigen::Vector2d& dq) override {
    ++commands;
    planning::ReachObservation o;
    const Eigen::Vector2d next = q_ + dq;
    o.blocked = wall_(kPxPerRad * next);
    if (!o.blocked) q_ = next;
    o.found = true;
    o.q = q_;
    o.body_px = kPxPerRad * q_;
    visited.push_back(o.body_px);
    return o;
  }
  planning::ReachObservation now() const { return {true, kPxPerRad * q_, q_, false}; }
  int commands = 0;
  std::vector<Eigen::Vector2d> visited;

 private:
  Eigen::Vector2d q_;
  std::function<bool(const Eigen::Vector2d&)> wall_;
};

bool noWall(const Eigen::Vector2d&) { return false; }

}  // namespace

TEST(ReachLoop, ReachesATargetInFreeSpaceAlongTheGrid) {
  planning::GridPlanner planner(fiveByFive());
  FakeArm arm({10, 10}, noWall);
  std::vector<planning::ReachFeedback> fed;
  const planning::ReachResult r = planning::reach(planner, uniformJacobian(), arm, arm.now(), {90, 10}, {},
                                                  [&](const planning::ReachFeedback& f) { fed.push_back(f); });
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.blocked, 0);
  EXPECT_EQ(r.steps, arm.commands);
  EXPECT_EQ(r.path.size(), static_cast<std::size_t>(r.steps) + 1);
  EXPECT_LE((r.path.back() - Eigen::Vector2d(90, 10)).norm(), 10.0);  // half a cell
  for (const Eigen::Vector2d& p : r.path) EXPECT_NEAR(p.y(), 10.0, 0.5);  // straight along the top row
  ASSERT_FALSE(fed.empty());
  EXPECT_LT(fed.front().value, fed.back().value);  // the value rises towards the target
}

TEST(ReachLoop, AWallIsLearntOnContactAndGoneAround) {
  // A wall across the top rows between the start and the target: x in [40, 60), y < 60.
  auto wall = [](const Eigen::Vector2d& p) { return p.x() >= 40 && p.x() < 60 && p.y() < 60; };
  planning::GridPlanner planner(fiveByFive());
  FakeArm arm({10, 10}, wall);
  const planning::ReachResult r = planning::reach(planner, uniformJacobian(), arm, arm.now(), {90, 10}, {});
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_GE(r.blocked, 1);
  EXPECT_GE(planner.blockedCount(), 1u);
  for (const Eigen::Vector2d& p : r.path) EXPECT_FALSE(wall(p)) << p.transpose();
  bool below = false;
  for (const Eigen::Vector2d& p : r.path) below = below || p.y() >= 60;
  EXPECT_TRUE(below) << "the path did not go around the wall";
  // What was learnt stays: the same goal again goes around without touching the wall.
  FakeArm again({10, 10}, wall);
  const planning::ReachResult second = planning::reach(planner, uniformJacobian(), again, again.now(), {90, 10}, {});
  ASSERT_TRUE(second.success) << second.reason;
  EXPECT_LE(second.blocked, r.blocked);  // no edge learnt twice
  EXPECT_LE(second.steps, r.steps);
}

TEST(ReachLoop, AnEnclosedTargetEndsWithAReasonNotAHang) {
  // The target's cell (the centre) walled in on every side.
  auto ring = [](const Eigen::Vector2d& p) {
    const bool inner = p.x() >= 40 && p.x() < 60 && p.y() >= 40 && p.y() < 60;
    const bool outer = p.x() >= 25 && p.x() < 75 && p.y() >= 25 && p.y() < 75;
    return outer && !inner;
  };
  planning::GridPlanner planner(fiveByFive());
  FakeArm arm({10, 10}, ring);
  planning::ReachConfig c;
  c.max_steps = 500;
  const planning::ReachResult r = planning::reach(planner, uniformJacobian(), arm, arm.now(), {50, 50}, c);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.reason.find("cannot be reached"), std::string::npos) << r.reason;
  EXPECT_LT(r.steps, 500);
}

TEST(ReachLoop, BadGoalsAndMissingPiecesEndWithAReason) {
  planning::GridPlanner planner(fiveByFive());
  FakeArm arm({10, 10}, noWall);
  planning::ReachResult r = planning::reach(planner, uniformJacobian(), arm, arm.now(), {150, 10}, {});
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.reason.find("outside"), std::string::npos);
  planning::ReachObservation lost;  // found = false
  r = planning::reach(planner, uniformJacobian(), arm, lost, {90, 10}, {});
  EXPECT_NE(r.reason.find("no body"), std::string::npos);
  jac::JacobianGrid empty(uniformJacobian().spec());  // no valid cell
  r = planning::reach(planner, empty, arm, arm.now(), {90, 10}, {});
  EXPECT_NE(r.reason.find("Jacobian"), std::string::npos);
  EXPECT_EQ(arm.commands, 0);
  planning::ReachConfig few;
  few.max_steps = 2;
  r = planning::reach(planner, uniformJacobian(), arm, arm.now(), {90, 90}, few);
  EXPECT_NE(r.reason.find("within 2 steps"), std::string::npos) << r.reason;
  EXPECT_EQ(r.steps, 2);
  few.max_steps = 0;
  EXPECT_THROW(planning::reach(planner, uniformJacobian(), arm, arm.now(), {90, 90}, few), planning::ConfigError);
}

TEST(ReachLoop, APreemptEndsTheGoalBeforeTheNextCommand) {
  planning::GridPlanner planner(fiveByFive());
  FakeArm arm({10, 10}, noWall);
  int asked = 0;
  const planning::ReachResult r = planning::reach(planner, uniformJacobian(), arm, arm.now(), {90, 90}, {}, {},
                                                  [&] { return ++asked > 3; });
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.steps, 3);
  EXPECT_EQ(arm.commands, 3);
  EXPECT_NE(r.reason.find("preempted"), std::string::npos) << r.reason;
}

TEST(ReachLoop, TheShortestGridPathIsTheManhattanDistanceInCells) {
  const planning::ImageGrid g = fiveByFive();
  EXPECT_EQ(planning::freeGridSteps(g, {10, 10}, {90, 10}), 4);
  EXPECT_EQ(planning::freeGridSteps(g, {10, 10}, {90, 90}), 8);
  EXPECT_EQ(planning::freeGridSteps(g, {55, 45}, {50, 50}), 0);
  EXPECT_FALSE(planning::freeGridSteps(g, {10, 10}, {150, 10}));
}

TEST(ReachLoop, ATransitionThatKeepsMissingItsCellIsSwitchedInsteadOfCyclingToMaxSteps) {
  // A slide: a command to the right out of cell (1, 2) puts the body one cell to the left instead, as an arm at a
  // joint limit may slide along it. From there the plan is right again, so without learning from the misses the
  // loop would cycle between the two cells until max_steps.
  class SlidingArm : public FakeArm {
   public:
    SlidingArm() : FakeArm({10, 50}, noWall) {}
    planning::ReachObservation move(const Eigen::Vector2d& dq) override {
      const Eigen::Vector2d p = now().body_px;
      if (p.x() >= 20 && p.x() < 40 && p.y() >= 40 && p.y() < 60 && dq.x() > 0) {
        return FakeArm::move(Eigen::Vector2d(-20.0, 0.0) / kPxPerRad);
      }
      return FakeArm::move(dq);
    }
  };
  planning::GridPlanner planner(fiveByFive());
  SlidingArm arm;
  planning::ReachConfig c;
  c.max_steps = 100;
  const planning::ReachResult r = planning::reach(planner, uniformJacobian(), arm, arm.now(), {90, 50}, c);
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.missed, 1);
  EXPECT_EQ(r.blocked, 0);
  EXPECT_LT(r.steps, 20);
  EXPECT_FALSE(planner.blocked(fiveByFive().index(1, 2), planning::Action::kRight))
      << "a switch for misses is kept for its goal only";
  EXPECT_EQ(planner.blockedCount(), 0u);
  c.max_misses = 0;
  EXPECT_THROW(planning::reach(planner, uniformJacobian(), arm, arm.now(), {90, 50}, c), planning::ConfigError);
}

TEST(ReachLoop, StallsThatNothingCallsBlockedSwitchTheTransitionOrEndTheGoalInTheTargetsCell) {
  // A wall nobody reports: the arm just does not move into it (blocked stays false), as with a collision learner
  // that did not assess the commands. The transition is switched after max_misses stalls and the plan goes round.
  class SilentWallArm : public FakeArm {
   public:
    SilentWallArm(const Eigen::Vector2d& start, std::function<bool(const Eigen::Vector2d&)> wall)
        : FakeArm(start, std::move(wall)) {}
    planning::ReachObservation move(const Eigen::Vector2d& dq) override {
      planning::ReachObservation o = FakeArm::move(dq);
      o.blocked = false;
      return o;
    }
  };
  planning::ReachConfig c;
  c.max_steps = 100;
  planning::GridPlanner planner(fiveByFive());
  SilentWallArm arm({10, 10}, [](const Eigen::Vector2d& p) { return p.x() >= 40 && p.x() < 60 && p.y() < 60; });
  const planning::ReachResult r = planning::reach(planner, uniformJacobian(), arm, arm.now(), {90, 10}, c);
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.blocked, 0);
  EXPECT_GE(r.missed, 1);
  EXPECT_LT(r.steps, 40);

  // In the target's own cell (x in [20, 40)), a silent wall at x = 30 between the body and the target: the goal ends
  // with the reason after max_misses stalls, not at max_steps.
  planning::GridPlanner again(fiveByFive());
  SilentWallArm stuck_arm({22, 10}, [](const Eigen::Vector2d& p) { return p.x() >= 30; });
  const planning::ReachResult stuck = planning::reach(again, uniformJacobian(), stuck_arm, stuck_arm.now(), {38, 10}, c);
  EXPECT_FALSE(stuck.success);
  EXPECT_EQ(stuck.steps, c.max_misses);
  EXPECT_NE(stuck.reason.find("stalled"), std::string::npos) << stuck.reason;
}

TEST(ReachLoop, WhatEarlierGoalsLearntIsForgottenOnceWhenItLeavesNoWay) {
  // Earlier goals switched every way into the target's column; the arm can in fact go straight there.
  planning::GridPlanner planner(fiveByFive());
  const planning::ImageGrid g = fiveByFive();
  for (int j = 0; j < 5; ++j) {
    planner.block(g.index(3, j), planning::Action::kRight);
    if (j > 0) planner.block(g.index(4, j), planning::Action::kUp);
    if (j < 4) planner.block(g.index(4, j), planning::Action::kDown);
  }
  FakeArm arm({10, 10}, noWall);
  const planning::ReachResult r = planning::reach(planner, uniformJacobian(), arm, arm.now(), {90, 10}, {});
  ASSERT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.forgotten, 1);
  EXPECT_EQ(planner.blockedCount(), 0u);  // nothing was met again

  // A real enclosure is met again after forgetting, and the goal ends with the reason.
  auto ring = [](const Eigen::Vector2d& p) {
    const bool inner = p.x() >= 40 && p.x() < 60 && p.y() >= 40 && p.y() < 60;
    const bool outer = p.x() >= 25 && p.x() < 75 && p.y() >= 25 && p.y() < 75;
    return outer && !inner;
  };
  planning::GridPlanner enclosed(fiveByFive());
  FakeArm first({10, 10}, ring);
  planning::ReachConfig c;
  c.max_steps = 500;
  EXPECT_FALSE(planning::reach(enclosed, uniformJacobian(), first, first.now(), {50, 50}, c).success);
  FakeArm second({10, 10}, ring);
  const planning::ReachResult again = planning::reach(enclosed, uniformJacobian(), second, second.now(), {50, 50}, c);
  EXPECT_FALSE(again.success);
  EXPECT_EQ(again.forgotten, 1);
  EXPECT_NE(again.reason.find("cannot be reached"), std::string::npos) << again.reason;
  EXPECT_LT(again.steps, 500);
}
