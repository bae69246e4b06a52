#include "visual_collision_learning/evaluation/run_status_accumulator.h"

#include <gtest/gtest.h>

namespace vcl = visual_collision_learning;
namespace ev = vcl::evaluation;

TEST(RunStatusAccumulator, SeedAbortedAndPhasesOfTheLastReport) {
  ev::RunStatusAccumulator run;
  vcl::Json before = vcl::Json::object();
  run.writeTo(before);
  EXPECT_EQ(before.dump(), "{\n  \"seed\": 0,\n  \"aborted\": false,\n  \"phases\": []\n}\n");
  run.update(42, "body_acquisition", {"body_acquisition", "jacobian_learning"});
  run.update(42, "aborted", {"body_acquisition", "jacobian_learning"});
  vcl::Json after = vcl::Json::object();
  run.writeTo(after);
  EXPECT_EQ(after.dump(),
            "{\n  \"seed\": 42,\n  \"aborted\": true,\n  \"phases\": [\"body_acquisition\", \"jacobian_learning\"]\n}\n");
}
