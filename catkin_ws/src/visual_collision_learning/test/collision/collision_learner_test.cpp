#include "visual_collision_learning/collision/collision_learner.h"

#include "../support/config_test_support.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <tuple>
#include <limits>
#include <memory>
#include <vector>

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;
namespace jac = visual_collision_learning::jacobian;
namespace fs = std::filesystem;

namespace {

/// A keypoint of size 4 px at (x, y) with descriptor 200 e_dimension: distinct dimensions are 282.8 apart.
struct P {
  double x, y;
  int dimension;
};

vision::FeatureSet frame(const std::vector<P>& points) {
  vision::FeatureSet f;
  f.descriptors = cv::Mat::zeros(static_cast<int>(points.size()), vision::kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < points.size(); ++i) {
    vision::Keypoint k;
    k.x = static_cast<float>(points[i].x);
    k.y = static_cast<float>(points[i].y);
    k.size = 4.0f;
    f.keypoints.push_back(k);
    f.descriptors.at<float>(static_cast<int>(i), points[i].dimension) = 200.0f;
  }
  return f;
}

std::vector<P> operator+(std::vector<P> a, const std::vector<P>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<P> shifted(std::vector<P> points, double dx, double dy) {
  for (P& p : points) {
    p.x += dx;
    p.y += dy;
  }
  return points;
}

/// Static scene far from the arm: e100..e104.
const std::vector<P> kBackground{{300, 300, 100}, {320, 300, 101}, {340, 300, 102}, {360, 300, 103}, {380, 300, 104}};
/// The arm around its body position (100, 100): e10..e13.
const std::vector<P> kArm{{95, 100, 10}, {100, 95, 11}, {105, 100, 12}, {100, 105, 13}};
/// What appears at the contact, the arm at (110, 100): three obstacle features near it (e20..e22), one noise
/// feature near it (e50, in the noise store), one feature far away (e23).
const std::vector<P> kContact{{115, 105, 20}, {105, 94, 21}, {118, 96, 22}};
const std::vector<P> kNoiseNearArm{{112, 108, 50}};
const std::vector<P> kFarAway{{400, 50, 23}};

/// J = 100 I px/rad everywhere: dq = (0.1, 0) rad should move the body by (10, 0) px.
std::shared_ptr<const jac::JacobianGrid> uniformGrid() {
  auto grid = std::make_shared<jac::JacobianGrid>();
  for (int i = 0; i < grid->spec().n1; ++i) {
    for (int j = 0; j < grid->spec().n2; ++j) {
      jac::JacobianCell c;
      c.valid = true;
      c.J = 100.0 * Eigen::Matrix2d::Identity();
      grid->setCell(i, j, c);
    }
  }
  return grid;
}

std::shared_ptr<const vision::NoiseFeatureStore> noiseStore() {
  auto store = std::make_shared<vision::NoiseFeatureStore>();
  store->add(frame({{0, 0, 50}}), {0});
  return store;
}

collision::StepInput input(const std::vector<P>& before, const std::vector<P>& after, Eigen::Vector2d dq) {
  collision::StepInput in;
  in.before = frame(before);
  in.after = frame(after);
  in.q_before = Eigen::Vector2d(0.3, 1.5);
  in.dq_commanded = dq;
  in.q_after = in.q_before + dq;
  return in;
}

collision::BodyEstimate at(double x, double y) { return collision::BodyEstimate{true, Eigen::Vector2d(x, y)}; }

std::vector<int> indicesOf(const vision::FeatureSet& f, const std::vector<int>& dimensions) {
  std::vector<int> out;
  for (std::size_t i = 0; i < f.size(); ++i) {
    for (int d : dimensions) {
      if (f.descriptors.at<float>(static_cast<int>(i), d) != 0.0f) out.push_back(static_cast<int>(i));
    }
  }
  return out;
}

const collision::Recognition& recognition(const collision::StepReport& r, const std::string& name) {
  for (const auto& rec : r.recognitions) {
    if (rec.recognizer == name) return rec;
  }
  static const collision::Recognition none;
  ADD_FAILURE() << "no recognition by " << name;
  return none;
}

}  // namespace

TEST(CollisionLearner, FreeStepThenBlockedStepsThenRecognition) {
  collision::CollisionLearner learner(collision::CollisionLearnerConfig(), uniformGrid(), noiseStore());
  ASSERT_EQ(learner.switcher().modelCount(), 1u);

  // 1. Free: the arm moves by (10, 0) as predicted; the body detector finds it at (110, 100).
  collision::StepInput free = input(kBackground + kArm, kBackground + shifted(kArm, 10, 0), {0.1, 0.0});
  free.body_before = at(100, 100);
  free.body_after = at(110, 100);
  const collision::StepReport r1 = learner.step(free);
  ASSERT_TRUE(r1.evaluated) << r1.reason;
  EXPECT_EQ(r1.responsible_model, 0);
  EXPECT_EQ(r1.responsible_name, "jacobian");
  EXPECT_FALSE(r1.blocked);
  EXPECT_FALSE(r1.switching.created);
  EXPECT_NEAR(r1.switching.errors[0], 0.0, 1e-9);
  EXPECT_NEAR(r1.predicted_motion_px.x(), 10.0, 1e-9);
  EXPECT_EQ(r1.observation, collision::ObservationSource::kBodyDetector);
  EXPECT_FALSE(r1.emerged_counted);  // the body was found and nothing is memorised: the frames are not compared
  EXPECT_TRUE(r1.emerged.empty());
  EXPECT_FALSE(r1.learned);
  EXPECT_EQ(r1.model_names, (std::vector<std::string>{"jacobian"}));
  EXPECT_EQ(r1.body_tracked.position_px, Eigen::Vector2d(110, 100));
  ASSERT_EQ(r1.recognitions.size(), 2u);
  EXPECT_EQ(r1.recognitions[0].recognizer, "paper");
  EXPECT_EQ(r1.recognitions[1].recognizer, "consistent");
  for (const auto& rec : r1.recognitions) {
    EXPECT_FALSE(rec.collision);
    EXPECT_NE(rec.reason.find("memory is empty"), std::string::npos) << rec.reason;
  }

  // 2. Blocked: the same command, the arm stays at (110, 100); new features appear. No body found (nothing moved):
  //    x(t) is the tracked one, x(t + dt) - x(t) the median motion (0) of the matches around it.
  const std::vector<P> contact_frame = kBackground + shifted(kArm, 10, 0) + kContact + kNoiseNearArm + kFarAway;
  collision::StepInput blocked = input(kBackground + shifted(kArm, 10, 0), contact_frame, {0.1, 0.0});
  blocked.q_after = blocked.q_before;  // the joints did not move (reported beside, not used)
  const collision::StepReport r2 = learner.step(blocked);
  ASSERT_TRUE(r2.evaluated) << r2.reason;
  EXPECT_EQ(r2.body_before.position_px, Eigen::Vector2d(110, 100));
  EXPECT_EQ(r2.observation, collision::ObservationSource::kLocalMotion);
  EXPECT_EQ(r2.local_motion.count, 4);
  EXPECT_EQ(r2.observed_motion_px, Eigen::Vector2d(0, 0));
  EXPECT_TRUE(r2.blocked);
  EXPECT_TRUE(r2.joints_blocked);
  EXPECT_TRUE(r2.switching.created);
  EXPECT_EQ(r2.responsible_model, 1);
  EXPECT_EQ(r2.responsible_name, "static");
  EXPECT_EQ(r2.model_names, (std::vector<std::string>{"jacobian", "static"}));
  const vision::FeatureSet after2 = frame(contact_frame);
  EXPECT_EQ(r2.emerged, indicesOf(after2, {20, 21, 22, 50, 23}));
  EXPECT_TRUE(r2.learned);
  EXPECT_EQ(r2.filtered.kept, indicesOf(after2, {20, 21, 22}));
  ASSERT_EQ(r2.filtered.dropped.size(), 2u);
  EXPECT_EQ(r2.filtered.dropped[0].index, indicesOf(after2, {50})[0]);
  EXPECT_EQ(r2.filtered.dropped[0].reason, collision::DropReason::kNoise);
  EXPECT_EQ(r2.filtered.dropped[1].index, indicesOf(after2, {23})[0]);
  EXPECT_EQ(r2.filtered.dropped[1].reason, collision::DropReason::kFarFromBody);
  EXPECT_EQ(r2.memorised, indicesOf(after2, {20, 21, 22}));
  EXPECT_EQ(r2.memory_size, 3u);
  ASSERT_EQ(learner.memory().size(), 3u);
  EXPECT_EQ(learner.memory().entry(0).body_px, Eigen::Vector2d(110, 100));
  EXPECT_EQ(learner.memory().entry(0).dq, Eigen::Vector2d(0.1, 0.0));
  EXPECT_EQ(r2.body_tracked.position_px, Eigen::Vector2d(110, 100));  // a blocked step keeps x
  // The contact frame itself is recognised by both.
  EXPECT_TRUE(recognition(r2, "paper").collision) << recognition(r2, "paper").reason;
  EXPECT_TRUE(recognition(r2, "consistent").collision) << recognition(r2, "consistent").reason;

  // 3. Blocked again: the static model accounts, nothing new is created or emerges (the same image).
  const collision::StepReport r3 = learner.step(input(contact_frame, contact_frame, {0.1, 0.0}));
  ASSERT_TRUE(r3.evaluated) << r3.reason;
  EXPECT_TRUE(r3.blocked);
  EXPECT_FALSE(r3.switching.created);
  EXPECT_EQ(r3.responsible_model, 1);
  EXPECT_EQ(learner.switcher().modelCount(), 2u);
  EXPECT_FALSE(r3.emerged_since_earlier_frame);
  EXPECT_TRUE(r3.emerged.empty());
  EXPECT_TRUE(r3.memorised.empty());
  EXPECT_EQ(r3.memory_size, 3u);

  // 4. Later, a free step upwards with the obstacle's features in view near the arm: recognised.
  const std::vector<P> later = kBackground + shifted(kArm, 10, -10) + kContact;
  collision::StepInput up = input(contact_frame, later, {0.0, -0.1});
  up.body_after = at(110, 90);
  const collision::StepReport r4 = learner.step(up);
  EXPECT_EQ(r4.responsible_model, 0);
  EXPECT_FALSE(r4.blocked);
  EXPECT_FALSE(r4.learned);
  const collision::Recognition& paper4 = recognition(r4, "paper");
  const collision::Recognition& consistent4 = recognition(r4, "consistent");
  EXPECT_TRUE(paper4.collision) << paper4.reason;
  EXPECT_TRUE(consistent4.collision) << consistent4.reason;
  EXPECT_EQ(consistent4.feature_indices, indicesOf(frame(later), {20, 21, 22}));
  EXPECT_EQ(consistent4.memory_indices, (std::vector<int>{0, 1, 2}));

  // 5. A frame without them: nothing.
  collision::StepInput plain = input(later, kBackground + shifted(kArm, 10, -20), {0.0, -0.1});
  plain.body_after = at(110, 80);
  const collision::StepReport r5 = learner.step(plain);
  for (const auto& rec : r5.recognitions) EXPECT_FALSE(rec.collision) << rec.recognizer << ": " << rec.reason;
}

// With a simulator that stops at the contact, the contact image comes with a partial move the Jacobian model
// still accounts for; the next push cannot move at all and shows the same image again. What it memorises
// must be what emerged with the move into contact, not nothing.
TEST(CollisionLearner, APushThatCannotMoveLearnsWhatEmergedWithTheMoveIntoContact) {
  collision::CollisionLearnerConfig config;
  config.emerged_since_last_move = true;
  collision::CollisionLearner learner(config, uniformGrid(), noiseStore());
  // 1. Free move to (110, 100).
  collision::StepInput free = input(kBackground + kArm, kBackground + shifted(kArm, 10, 0), {0.1, 0.0});
  free.body_before = at(100, 100);
  free.body_after = at(110, 100);
  ASSERT_FALSE(learner.step(free).blocked);
  // 2. A move of 8 of the 10 px predicted, into contact: the contact's features appear; not blocked (80 %).
  const std::vector<P> contact_frame = kBackground + shifted(kArm, 18, 0) + shifted(kContact, 8, 0);
  collision::StepInput partial = input(kBackground + shifted(kArm, 10, 0), contact_frame, {0.1, 0.0});
  partial.body_after = at(118, 100);
  const collision::StepReport r2 = learner.step(partial);
  ASSERT_TRUE(r2.evaluated) << r2.reason;
  EXPECT_FALSE(r2.blocked);
  EXPECT_FALSE(r2.learned);
  // 3. The next push cannot move: the same image. Blocked, the static model is created and takes over, and
  //    the contact's features (against step 2's before frame) are memorised.
  const collision::StepReport r3 = learner.step(input(contact_frame, contact_frame, {0.1, 0.0}));
  ASSERT_TRUE(r3.evaluated) << r3.reason;
  EXPECT_TRUE(r3.blocked);
  EXPECT_EQ(r3.responsible_model, 1);
  EXPECT_TRUE(r3.emerged_since_earlier_frame);
  const vision::FeatureSet after3 = frame(contact_frame);
  EXPECT_EQ(r3.memorised, indicesOf(after3, {20, 21, 22}));
  // After a repositioning (resetBodyPosition) no earlier frame is used.
  learner.resetBodyPosition();
  collision::StepInput again = input(contact_frame, contact_frame, {0.1, 0.0});
  again.body_before = at(118, 100);
  const collision::StepReport r4 = learner.step(again);
  EXPECT_FALSE(r4.emerged_since_earlier_frame);
  EXPECT_TRUE(r4.emerged.empty());
}

TEST(CollisionLearner, TheVetoKeepsAFreeStepWithAStaticBackgroundFromLookingBlocked) {
  // Five static background keypoints around the body outnumber the four arm keypoints that moved by (10, 0): the
  // median motion around x(t) is 0.
  const std::vector<P> around{{88, 88, 30}, {112, 88, 31}, {88, 112, 32}, {112, 112, 33}, {100, 120, 34}};
  collision::StepInput free = input(around + kArm, around + shifted(kArm, 10, 0), {0.1, 0.0});
  free.body_before = at(100, 100);  // no body_after: the detector missed it

  collision::CollisionLearner with_veto(collision::CollisionLearnerConfig(), uniformGrid(), noiseStore());
  const collision::StepReport r = with_veto.step(free);
  EXPECT_TRUE(r.local_motion.valid);
  EXPECT_EQ(r.local_motion.count, 9);
  EXPECT_NEAR(r.local_motion.displacement_px.x(), 0.0, 1e-9);
  EXPECT_TRUE(r.moved_as_predicted.valid);
  EXPECT_EQ(r.moved_as_predicted.count, 4);
  EXPECT_EQ(r.observation, collision::ObservationSource::kVetoMotion);
  EXPECT_FALSE(r.blocked);
  EXPECT_EQ(r.responsible_model, 0);
  EXPECT_EQ(with_veto.switcher().modelCount(), 1u);
  EXPECT_EQ(r.body_tracked.position_px, Eigen::Vector2d(110, 100));

  collision::CollisionLearnerConfig off;
  off.local_motion.veto_min_matches = 0;
  collision::CollisionLearner without(off, uniformGrid(), noiseStore());
  const collision::StepReport w = without.step(free);
  EXPECT_TRUE(w.blocked);  // the false contact the veto prevents
  EXPECT_EQ(w.responsible_model, 1);
}

TEST(CollisionLearner, RecognitionOnlyRunsLoadTheMemoryAndNeverChangeIt) {
  char tmpl[] = "/tmp/collision_learner_test.XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  const std::string path = (dir / collision::kCollisionFeatureFileName).string();

  const std::vector<P> contact_frame = kBackground + shifted(kArm, 10, 0) + kContact;
  {
    collision::CollisionLearner learner(collision::CollisionLearnerConfig(), uniformGrid(), noiseStore());
    collision::StepInput blocked = input(kBackground + shifted(kArm, 10, 0), contact_frame, {0.1, 0.0});
    blocked.body_before = at(110, 100);
    ASSERT_EQ(learner.step(blocked).memorised.size(), 3u);
    learner.saveMemory(path);
  }
  collision::CollisionLearnerConfig config;
  config.learning = false;
  config.recognizers = {"consistent"};
  collision::CollisionLearner learner(config, uniformGrid(), noiseStore());
  learner.loadMemory(path);
  ASSERT_EQ(learner.memory().size(), 3u);
  // A blocked step with new features: recognised, not memorised.
  collision::StepInput blocked = input(kBackground + shifted(kArm, 10, 0), contact_frame + kFarAway, {0.1, 0.0});
  blocked.body_before = at(110, 100);
  const collision::StepReport r = learner.step(blocked);
  EXPECT_TRUE(r.blocked);
  EXPECT_FALSE(r.learned);
  EXPECT_TRUE(r.memorised.empty());
  EXPECT_EQ(learner.memory().size(), 3u);
  ASSERT_EQ(r.recognitions.size(), 1u);
  EXPECT_TRUE(r.recognitions[0].collision) << r.recognitions[0].reason;
  EXPECT_THROW(learner.loadMemory((dir / "missing.yml").string()), collision::CollisionMemoryFileError);
  EXPECT_EQ(learner.memory().size(), 3u);
  fs::remove_all(dir);
}

TEST(CollisionLearner, FramesAreComparedOnlyWhereTheEmergedFeaturesAreWanted) {
  // A free step whose body was found needs no matching: by default nothing is compared (the closed loop waits).
  collision::StepInput free = input(kBackground + kArm, kBackground + shifted(kArm, 10, 0) + kContact, {0.1, 0.0});
  free.body_before = at(100, 100);
  free.body_after = at(110, 100);
  collision::CollisionLearner lazy(collision::CollisionLearnerConfig(), uniformGrid(), noiseStore());
  const collision::StepReport r = lazy.step(free);
  ASSERT_TRUE(r.evaluated) << r.reason;
  EXPECT_FALSE(r.emerged_counted);
  EXPECT_TRUE(r.emerged.empty());
  // Asked for every step, the same step counts what appeared (the contact marks matched nothing before).
  collision::CollisionLearnerConfig every;
  every.emerged_every_step = true;
  collision::CollisionLearner eager(every, uniformGrid(), noiseStore());
  const collision::StepReport e = eager.step(free);
  EXPECT_TRUE(e.emerged_counted);
  EXPECT_EQ(e.emerged, indicesOf(frame(kBackground + shifted(kArm, 10, 0) + kContact), {20, 21, 22}));
  // Either way the verdicts are the same.
  EXPECT_EQ(r.blocked, e.blocked);
  EXPECT_EQ(r.responsible_model, e.responsible_model);
  // Without a found body the matches give its motion: the frames are compared anyway, and what emerged is counted.
  collision::StepInput unseen = free;
  unseen.body_after = collision::BodyEstimate();
  collision::CollisionLearner lazy_unseen(collision::CollisionLearnerConfig(), uniformGrid(), noiseStore());
  const collision::StepReport u = lazy_unseen.step(unseen);
  EXPECT_EQ(u.observation, collision::ObservationSource::kVetoMotion);  // the matches that moved as predicted
  EXPECT_TRUE(u.emerged_counted);
  EXPECT_EQ(u.emerged, e.emerged);
}

TEST(CollisionLearner, GivenMatchesAreUsedAndCheckedBeforeAnythingChanges) {
  collision::CollisionLearnerConfig config;
  config.emerged_every_step = true;  // so that the given matches show in emerged
  collision::CollisionLearner learner(config, uniformGrid(), noiseStore());
  collision::StepInput free = input(kBackground + kArm, kBackground + shifted(kArm, 10, 0), {0.1, 0.0});
  free.body_before = at(100, 100);
  free.body_after = at(110, 100);
  // The caller's matches (here: none at all), used as given: every after keypoint is then "emerged".
  free.matches = vision::MatchResult();
  for (int j = 0; j < 9; ++j) free.matches->unmatched_after.push_back(j);
  EXPECT_EQ(learner.step(free).emerged.size(), 9u);
  EXPECT_EQ(learner.bodyPosition().position_px, Eigen::Vector2d(110, 100));

  collision::StepInput bad = free;
  bad.body_before = at(300, 300);
  bad.body_after = at(310, 300);
  bad.matches->matches.push_back(vision::Match{0, 42, 0.0f});
  EXPECT_THROW(learner.step(bad), std::invalid_argument);
  bad = free;
  bad.q_before.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(learner.step(bad), std::invalid_argument);
  bad = free;
  bad.body_after = at(std::numeric_limits<double>::infinity(), 0);
  EXPECT_THROW(learner.step(bad), std::invalid_argument);
  bad = free;
  bad.after.descriptors = cv::Mat::zeros(2, vision::kDescriptorSize, CV_32F);
  EXPECT_THROW(learner.step(bad), std::invalid_argument);
  EXPECT_EQ(learner.bodyPosition().position_px, Eigen::Vector2d(110, 100));  // unchanged
}

TEST(CollisionLearner, WithoutJacobianOrBodyNothingIsEvaluated) {
  collision::CollisionLearner learner(collision::CollisionLearnerConfig(), std::make_shared<jac::JacobianGrid>(),
                                      noiseStore());
  collision::StepInput step = input(kBackground + kArm, kBackground + shifted(kArm, 10, 0), {0.1, 0.0});
  step.body_before = at(100, 100);
  step.body_after = at(110, 100);
  const collision::StepReport r = learner.step(step);
  EXPECT_FALSE(r.evaluated);
  EXPECT_NE(r.reason.find("no valid cell"), std::string::npos) << r.reason;
  EXPECT_EQ(r.responsible_model, -1);
  EXPECT_EQ(r.body_tracked.position_px, Eigen::Vector2d(110, 100));  // still tracked

  learner.setJacobianGrid(uniformGrid());
  learner.resetBodyPosition();
  step.body_before = collision::BodyEstimate();
  const collision::StepReport unknown = learner.step(step);
  EXPECT_FALSE(unknown.evaluated);
  EXPECT_NE(unknown.reason.find("x(t) unknown"), std::string::npos) << unknown.reason;
  EXPECT_TRUE(learner.bodyPosition().known);  // the body found after the step
  EXPECT_TRUE(learner.step(step).evaluated);  // now x(t) is the tracked one
}

TEST(CollisionLearnerConfig, AGeometricPoseNeedingMoreFeaturesThanAnObstacleHasIsRefused) {
  collision::CollisionLearnerConfig c;
  c.geometric.min_inliers = 6;
  c.geometric_learning.min_features = 5;
  try {
    c.validate();
    ADD_FAILURE();
  } catch (const collision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "collision.geometric.min_inliers");
    EXPECT_NE(std::string(e.what()).find("min_features (5)"), std::string::npos) << e.what();
  }
}

TEST(CollisionLearnerConfig, ValidationNamesTheField) {
  auto field = [](const collision::CollisionLearnerConfig& c) {
    return visual_collision_learning::testing::rejectedField(c);
  };
  collision::CollisionLearnerConfig c;
  EXPECT_EQ(field(c), "(accepted)");
  c.switcher.sigma_px = -1.0;
  EXPECT_EQ(field(c), "collision.switcher.sigma_px");
  c = collision::CollisionLearnerConfig();
  c.local_motion.veto_fraction = 0.0;
  EXPECT_EQ(field(c), "collision.local_motion.veto_fraction");
  c = collision::CollisionLearnerConfig();
  c.local_motion.radius_px = 0.0;
  EXPECT_EQ(field(c), "collision.local_motion.radius_px");
  c = collision::CollisionLearnerConfig();
  c.memory.max_entries = -3;
  EXPECT_EQ(field(c), "collision.memory.max_entries");
  c = collision::CollisionLearnerConfig();
  c.recognizers = {"paper", "oracle"};
  EXPECT_EQ(field(c), "collision.recognizers");
  c.recognizers = {"paper", "paper"};
  EXPECT_EQ(field(c), "collision.recognizers");
  c = collision::CollisionLearnerConfig();
  c.matching.ratio = 2.0;
  EXPECT_EQ(field(c), "collision.matching.ratio");
  try {
    c.validate();
  } catch (const collision::ConfigError& e) {
    EXPECT_STREQ(e.what(), "collision.matching.ratio: must be in (0, 1], got 2");
  }
  EXPECT_THROW(collision::CollisionLearner(c, uniformGrid(), noiseStore()), collision::ConfigError);
  EXPECT_THROW(collision::CollisionLearner(collision::CollisionLearnerConfig(), nullptr, noiseStore()),
               std::invalid_argument);
  EXPECT_THROW(collision::CollisionLearner(collision::CollisionLearnerConfig(), uniformGrid(), nullptr),
               std::invalid_argument);
}

// The arm's own appearance is in every image: an emerged feature that was seen on the freely moving body
// (a body cluster member) cannot tell a collision and is not memorised.
TEST(CollisionLearner, FeaturesSeenOnTheMovingBodyAreNotMemorised) {
  collision::CollisionLearner learner(collision::CollisionLearnerConfig(), uniformGrid(), noiseStore());
  // While moving freely, e21 was a member of the body cluster.
  const vision::FeatureSet seen = frame(kArm + std::vector<P>{{60, 60, 21}});
  learner.addBodyFeatures(seen, {4});
  EXPECT_EQ(learner.bodyFeatures().size(), 1u);
  collision::StepInput free = input(kBackground + kArm, kBackground + shifted(kArm, 10, 0), {0.1, 0.0});
  free.body_before = at(100, 100);
  free.body_after = at(110, 100);
  learner.step(free);
  const std::vector<P> contact_frame = kBackground + shifted(kArm, 10, 0) + kContact;
  const collision::StepReport r = learner.step(input(kBackground + shifted(kArm, 10, 0), contact_frame, {0.1, 0.0}));
  ASSERT_TRUE(r.learned) << r.reason;
  const vision::FeatureSet after = frame(contact_frame);
  EXPECT_EQ(r.memorised, indicesOf(after, {20, 22}));  // e21 dropped: seen on the body
  ASSERT_EQ(r.filtered.dropped.size(), 1u);
  EXPECT_EQ(r.filtered.dropped[0].index, indicesOf(after, {21})[0]);
  EXPECT_EQ(r.filtered.dropped[0].reason, collision::DropReason::kBodyFeature);
  EXPECT_THROW(learner.addBodyFeatures(seen, {9}), std::invalid_argument);
}

TEST(CollisionLearner, LiveParametersChangeTheSwitcherAndRecognisersOnly) {
  collision::CollisionLearner learner(collision::CollisionLearnerConfig(), uniformGrid(), noiseStore());
  collision::CollisionLearnerConfig live;
  live.switcher.sigma_px = 4.0;
  live.consistent.min_matches = 5;
  live.paper.ratio = 0.7;
  const bool learning = learner.config().learning;
  live.learning = !learning;       // not a live parameter: the driver's switch stays
  live.memory.max_entries = 7;     // nor is the memory's size
  learner.setLiveConfig(live);
  EXPECT_DOUBLE_EQ(learner.switcher().config().sigma_px, 4.0);
  EXPECT_EQ(learner.config().consistent.min_matches, 5);
  EXPECT_DOUBLE_EQ(learner.config().paper.ratio, 0.7);
  EXPECT_EQ(learner.config().learning, learning);
  EXPECT_NE(learner.config().memory.max_entries, 7);
  collision::CollisionLearnerConfig bad = live;
  bad.consistent.ratio = 0.0;  // out of (0, 1]: refused, nothing changes
  EXPECT_THROW(learner.setLiveConfig(bad), collision::ConfigError);
  EXPECT_DOUBLE_EQ(learner.config().consistent.ratio, collision::CollisionLearnerConfig().consistent.ratio);
  EXPECT_DOUBLE_EQ(learner.switcher().config().sigma_px, 4.0);
}

namespace {

/// Depth for the frames above: a table 1 m away seen by f = 400 px, (cx, cy) = (320, 240), with the given pixels
/// raised to z (a (2r+1)^2 patch each).
std::shared_ptr<const collision::DepthImage> depthWith(const std::vector<std::tuple<double, double, int, double>>& raised) {
  auto d = std::make_shared<collision::DepthImage>();
  d->width = 640;
  d->height = 480;
  d->depth_m.assign(640 * 480, 1.0f);
  d->fx = d->fy = 400.0;
  d->cx = 320.0;
  d->cy = 240.0;
  for (const auto& [x, y, r, z] : raised) {
    for (int v = static_cast<int>(std::lround(y)) - r; v <= static_cast<int>(std::lround(y)) + r; ++v) {
      for (int u = static_cast<int>(std::lround(x)) - r; u <= static_cast<int>(std::lround(x)) + r; ++u) {
        d->depth_m[static_cast<std::size_t>(v * 640 + u)] = static_cast<float>(z);
      }
    }
  }
  return d;
}

}  // namespace

TEST(CollisionLearner, TheGeometricRecogniserLearnsTheContactFromDepthAndFindsItAgain) {
  collision::CollisionLearnerConfig config;
  config.recognizers = {"geometric"};
  config.geometric_learning.min_frames = 3;
  collision::CollisionLearner learner(config, uniformGrid(), noiseStore());
  // A box right of the arm's contact posture (110, 100), 10 cm tall; the arm 3 cm.
  const std::vector<P> box{{124, 100, 30}, {128, 94, 31}, {128, 106, 32}, {134, 100, 33}, {131, 97, 34}};
  const auto depthOf = [&](double arm_x, double arm_y) {
    std::vector<std::tuple<double, double, int, double>> raised{{arm_x, arm_y, 6, 0.97}};
    for (const P& p : box) raised.emplace_back(p.x, p.y, 1, 0.9);
    return depthWith(raised);
  };
  const std::vector<P> at_box = kBackground + shifted(kArm, 10, 0) + box;
  // Free into contact, blocked twice (the first blocked frame is the reference), then away twice.
  collision::StepInput in = input(kBackground + kArm + box, at_box, {0.1, 0.0});
  in.body_before = at(100, 100);
  in.body_after = at(110, 100);
  in.after_depth = depthOf(110, 100);
  EXPECT_EQ(learner.step(in).geometry_note, "");
  for (int k = 0; k < 2; ++k) {
    collision::StepInput push = input(at_box, at_box, {0.1, 0.0});
    push.after_depth = depthOf(110, 100);
    const collision::StepReport r = learner.step(push);
    EXPECT_TRUE(r.learned);
    EXPECT_EQ(r.geometry_note, "");
  }
  std::vector<P> last = at_box;
  for (int k = 1; k <= 2; ++k) {
    const std::vector<P> away = kBackground + shifted(kArm, 10, -20.0 * k) + box;
    collision::StepInput back = input(last, away, {0.0, -0.2});
    back.body_after = at(110, 100 - 20.0 * k);
    back.after_depth = depthOf(110, 100 - 20.0 * k);
    EXPECT_FALSE(learner.step(back).learned);
    last = away;
  }
  EXPECT_TRUE(learner.geometry().empty());  // learnt when learning ends
  const std::string said = learner.setLearning(false);
  EXPECT_NE(said.find("contact geometry learnt: 5 obstacle feature(s)"), std::string::npos) << said;
  ASSERT_EQ(learner.geometry().obstacle.size(), 5u);  // the box: the arm moved, the background is on the table
  EXPECT_EQ(learner.geometry().locus.size(), 1u);  // the same posture pushed twice: one point

  // Back at the box: a collision; 20 px (5 cm) off it: none; no depth: nothing to say.
  collision::StepInput again = input(last, at_box, {0.0, 0.4});
  again.body_after = at(110, 100);
  again.after_depth = depthOf(110, 100);
  const collision::StepReport hit = learner.step(again);
  EXPECT_TRUE(recognition(hit, "geometric").collision) << recognition(hit, "geometric").reason;
  EXPECT_EQ(recognition(hit, "geometric").feature_indices.size(), 5u);
  collision::StepInput off = input(at_box, kBackground + shifted(kArm, 10, -20) + box, {0.0, -0.2});
  off.body_after = at(110, 80);
  off.after_depth = depthOf(110, 80);
  EXPECT_FALSE(recognition(learner.step(off), "geometric").collision);
  collision::StepInput blind = input(at_box, at_box, {0.0, 0.0});
  const collision::Recognition none = recognition(learner.step(blind), "geometric");
  EXPECT_FALSE(none.collision);
  EXPECT_NE(none.reason.find("no depth image"), std::string::npos) << none.reason;
  // Ending a session that saw no contact keeps the geometry learnt.
  learner.setLearning(true);
  learner.step(off);
  EXPECT_NE(learner.setLearning(false).find("the one before is kept"), std::string::npos);
  EXPECT_EQ(learner.geometry().obstacle.size(), 5u);
}
