#include "visual_collision_learning/collision/step_assembler.h"

#include <gtest/gtest.h>

namespace col = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;

namespace {

struct Frame {
  int n = 0;
};

vision::StepInfo step(std::uint32_t id, std::int64_t stamp, double q_before, double dq) {
  vision::StepInfo s;
  s.id = id;
  s.stamp_ns = stamp;
  s.q_before = Eigen::Vector2d(q_before, 1.0);
  s.dq_commanded = Eigen::Vector2d(dq, 0.0);
  s.q_after = s.q_before + s.dq_commanded;
  return s;
}

std::shared_ptr<const Frame> frame(int n) { return std::make_shared<const Frame>(Frame{n}); }

col::BodyReading reading(std::uint32_t id, bool found, const Eigen::Vector2d& position) {
  col::BodyReading r;
  r.id = id;
  r.found = found;
  r.position_px = position;
  return r;
}

}  // namespace

TEST(StepAssembler, AProbeWaitsForItsBodyARepositioningMoveDoesNot) {
  col::StepAssembler<Frame> a(0, 1e-6, 0.2);
  a.addStep(step(0, 100, 0.0, 0.0));  // the chain's first command has no frame before it: never paired
  a.addFrame(100, frame(0));
  a.addStep(step(1, 200, 0.0, 0.5));  // a repositioning move (0.5 rad > 0.2)
  a.addFrame(200, frame(1));
  a.addStep(step(2, 300, 0.5, 0.05));  // a probe
  a.addFrame(300, frame(2));
  auto ready = a.takeReady();
  ASSERT_EQ(ready.size(), 1u);  // the probe waits
  EXPECT_EQ(ready[0].pair.step.id, 1u);
  EXPECT_FALSE(ready[0].probe);
  EXPECT_EQ(ready[0].pair.before->n, 0);
  EXPECT_EQ(ready[0].pair.after->n, 1);
  a.addBody(reading(2, true, Eigen::Vector2d(10, 20)));
  ready = a.takeReady();
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_TRUE(ready[0].probe);
  ASSERT_TRUE(ready[0].body.has_value());
  EXPECT_EQ(ready[0].body->position_px, Eigen::Vector2d(10, 20));
  EXPECT_EQ(ready[0].pair.after->n, 2);
}

TEST(StepAssembler, ABodyThatCameFirstIsKeptAndALostOneNeverStallsTheQueue) {
  col::StepAssembler<Frame> a(0, 1e-6, 0.2, 2);
  a.addBody(reading(1, false, Eigen::Vector2d::Zero()));  // before its step and frames
  a.addStep(step(0, 0, 0.0, 0.0));
  a.addFrame(0, frame(0));
  double q = 0.0;
  for (std::uint32_t id = 1; id <= 5; ++id) {
    a.addStep(step(id, 100 * id, q, 0.01));
    q += 0.01;
    a.addFrame(100 * id, frame(static_cast<int>(id)));
  }
  // 1 has its body; 2 never gets one and goes on once more than 2 later commands are complete behind it.
  const auto ready = a.takeReady();
  ASSERT_EQ(ready.size(), 3u);
  EXPECT_TRUE(ready[0].body.has_value());
  EXPECT_FALSE(ready[1].body.has_value());
  EXPECT_EQ(ready[1].pair.step.id, 2u);
  EXPECT_EQ(ready[2].pair.step.id, 3u);
}

TEST(StepAssembler, TheClusterRidesAlongWithTheBodyTheLearnerFollowsButIsNeverWaitedFor) {
  col::StepAssembler<Frame> a(0, 1e-6, 0.2);
  a.addStep(step(0, 0, 0.0, 0.0));
  a.addFrame(0, frame(0));
  a.addStep(step(1, 100, 0.0, 0.05));
  a.addFrame(100, frame(1));
  col::BodyReading cluster = reading(1, true, Eigen::Vector2d(30, 40));
  cluster.members = {4, 7};
  a.addClusterBody(cluster);
  EXPECT_TRUE(a.takeReady().empty());  // the probe waits for the body it follows, not for the cluster
  a.addBody(reading(1, true, Eigen::Vector2d(10, 20)));
  auto ready = a.takeReady();
  ASSERT_EQ(ready.size(), 1u);
  ASSERT_TRUE(ready[0].body && ready[0].cluster);
  EXPECT_EQ(ready[0].body->position_px, Eigen::Vector2d(10, 20));
  EXPECT_EQ(ready[0].cluster->members, (std::vector<int>{4, 7}));
  // A probe whose cluster never came goes on with the body alone.
  a.addStep(step(2, 200, 0.05, 0.05));
  a.addFrame(200, frame(2));
  a.addBody(reading(2, true, Eigen::Vector2d(11, 21)));
  ready = a.takeReady();
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_FALSE(ready[0].cluster.has_value());
}
