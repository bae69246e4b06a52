// A phase's count of missing observations: each warned about with topic, command and wait; a streak stops it.
#include "fake_ports.h"

#include "visual_collision_learning/experiment/missing_observations.h"

#include <gtest/gtest.h>

namespace ex = visual_collision_learning::experiment;
using ex::testing::RecordingProgress;

TEST(MissingObservations, EachMissingOneIsWarnedAboutWithTopicCommandAndWait) {
  RecordingProgress progress;
  ex::MissingObservations missing("body_acquisition", "body observation (body)", "the body detector running", 3);
  missing.record(progress, 7, true, 2.0);
  missing.record(progress, 9, false, 2.0);
  missing.record(progress, 11, true, 2.0);
  ASSERT_EQ(progress.warnings.size(), 1u);
  EXPECT_EQ(progress.warnings[0], "body_acquisition: no body observation (body) for command 9 within 2.0 s");
  EXPECT_EQ(missing.missing(), 1);
  EXPECT_EQ(missing.recorded(), 3);
  missing.summarise(progress);
  ASSERT_EQ(progress.warnings.size(), 2u);
  EXPECT_NE(progress.warnings[1].find("1 of 3 probes got no body observation (body)"), std::string::npos)
      << progress.warnings[1];
}

TEST(MissingObservations, AStreakOfLimitThrowsNamingTheIdsAndTheCulprit) {
  RecordingProgress progress;
  ex::MissingObservations missing("jacobian_learning", "body observation (body/tracked)", "the body tracker running", 3);
  missing.record(progress, 1, false, 1.0);
  missing.record(progress, 2, true, 1.0);  // breaks the streak
  missing.record(progress, 3, false, 1.0);
  missing.record(progress, 4, false, 1.0);
  try {
    missing.record(progress, 5, false, 1.0);
    FAIL() << "no exception";
  } catch (const ex::PortError& e) {
    EXPECT_STREQ(e.what(), "no body observation (body/tracked) for 3 commands in a row (ids 3..5, 1.0 s each): is the "
                           "body tracker running?");
  }
}

TEST(MissingObservations, NothingMissingSaysNothing) {
  RecordingProgress progress;
  ex::MissingObservations missing("collision_learning", "verdict (collision_state)", "the collision learner running", 1);
  missing.record(progress, 1, true, 1.0);
  missing.summarise(progress);
  EXPECT_TRUE(progress.warnings.empty());
  EXPECT_THROW(ex::MissingObservations("x", "y", "z", 0), std::invalid_argument);
}
