#include "visual_collision_learning/evaluation/body_extraction_accumulator.h"

#include <gtest/gtest.h>

namespace ev = visual_collision_learning::evaluation;

namespace {

ev::BodyVerdict verdict(bool found, bool near, bool on) {
  ev::BodyVerdict v;
  v.found = found;
  v.near_link = near;
  v.on_link = on;
  return v;
}

}  // namespace

TEST(BodyExtractionAccumulator, ScoresProbesOnlyAndAMissingVerdictIsNotFound) {
  ev::BodyExtractionAccumulator acc;
  EXPECT_FALSE(acc.hasData());
  acc.addVerdict("ratio", 1, verdict(true, true, true));
  acc.addVerdict("ratio", 2, verdict(true, true, false));
  acc.addVerdict("ratio", 3, verdict(false, false, false));
  acc.addVerdict("ratio", 99, verdict(true, true, true));  // a repositioning command: not a probe
  acc.addVerdict("plain", 1, verdict(true, true, false));
  for (std::uint32_t id : {4u, 3u, 2u, 1u}) acc.addProbe(id);  // labelled after their verdicts; 4 has none
  EXPECT_TRUE(acc.hasData());
  const ev::BodyTally t = acc.tally("ratio");
  EXPECT_EQ(t.poses, 4);
  EXPECT_EQ(t.found, 2);
  EXPECT_EQ(t.near, 2);
  EXPECT_EQ(t.on, 1);
  EXPECT_EQ(acc.tally("unknown").poses, 4);
  EXPECT_EQ(acc.tally("unknown").found, 0);
}

TEST(BodyExtractionAccumulator, BlockHasTheKeysOfMetricsJson) {
  ev::BodyExtractionAccumulator acc;
  acc.addVerdict("ratio", 1, verdict(true, true, true));
  acc.addVerdict("ratio", 2, verdict(true, true, false));
  acc.addVerdict("plain", 1, verdict(true, false, false));
  acc.addProbe(1);
  acc.addProbe(2);
  EXPECT_EQ(acc.block("ratio").dump(),
            "{\n"
            "  \"poses\": 2,\n"
            "  \"found_rate\": 1,\n"
            "  \"around_link_rate\": 1,\n"
            "  \"on_link_rate\": 0.5,\n"
            "  \"matcher\": \"ratio\",\n"
            "  \"by_matcher\": {\n"
            "    \"plain\": {\n"
            "      \"poses\": 2,\n"
            "      \"found_rate\": 0.5,\n"
            "      \"around_link_rate\": 0,\n"
            "      \"on_link_rate\": 0\n"
            "    },\n"
            "    \"ratio\": {\n"
            "      \"poses\": 2,\n"
            "      \"found_rate\": 1,\n"
            "      \"around_link_rate\": 1,\n"
            "      \"on_link_rate\": 0.5\n"
            "    }\n"
            "  }\n"
            "}\n");
}

TEST(BodyExtractionAccumulator, ThePrimaryMatcherIsListedEvenWithoutVerdicts) {
  ev::BodyExtractionAccumulator acc;
  acc.addVerdict("plain", 1, verdict(true, true, true));
  acc.addProbe(1);
  const std::string dump = acc.block("ratio").dump();
  EXPECT_NE(dump.find("\"ratio\": {\n      \"poses\": 1,\n      \"found_rate\": 0,"), std::string::npos) << dump;
}
