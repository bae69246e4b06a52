#include "visual_collision_learning/evaluation/timing_accumulator.h"

#include <gtest/gtest.h>

namespace ev = visual_collision_learning::evaluation;

TEST(TimingAccumulator, MediansOfTheStagesAndTheLastReportOfEachPhase) {
  ev::TimingAccumulator t;
  t.addFrame(10, 8);
  t.addFrame(20, 10);
  t.addFrame(12, 9);
  t.addBodyDetection(3);
  t.addBodyDetection(5);
  t.addPhase("jacobian_learning", 2.5, 10);
  t.addPhase("body_acquisition", 1, 3);
  t.addPhase("jacobian_learning", 3.5, 12);
  // Medians: SIFT + message 12 ms, body 5 ms (upper of 3 and 5), bare SIFT 9 ms; 17 / 9 = 1.88889.
  EXPECT_EQ(t.block(42.25).dump(),
            "{\n"
            "  \"wall_s\": 42.25,\n"
            "  \"frames\": 3,\n"
            "  \"feature_extraction_ms\": 12,\n"
            "  \"body_detection_ms\": 5,\n"
            "  \"pipeline_ms\": 17,\n"
            "  \"bare_sift_ms\": 9,\n"
            "  \"pipeline_to_sift_ratio\": 1.88889,\n"
            "  \"phases\": {\n"
            "    \"body_acquisition\": {\n"
            "      \"wall_s\": 1,\n"
            "      \"commands\": 3\n"
            "    },\n"
            "    \"jacobian_learning\": {\n"
            "      \"wall_s\": 3.5,\n"
            "      \"commands\": 12\n"
            "    }\n"
            "  }\n"
            "}\n");
}
