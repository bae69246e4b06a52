#include "visual_collision_learning/evaluation/sift_matching_accumulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace ev = visual_collision_learning::evaluation;

namespace {

ev::HandMatchCounts counts(int features, int success, int no_match, int wrong, int repeatable) {
  ev::HandMatchCounts c;
  c.features = features;
  c.success = success;
  c.no_match = no_match;
  c.wrong = wrong;
  c.repeatable = repeatable;
  return c;
}

}  // namespace

TEST(SiftMatchingAccumulator, SumsTheProbesThatHaveCounts) {
  ev::SiftMatchingAccumulator acc(3.0);
  acc.addCounts("ratio", 1, counts(10, 5, 3, 2, 8));
  acc.addCounts("ratio", 2, counts(6, 1, 4, 1, 2));
  acc.addCounts("ratio", 9, counts(100, 100, 0, 0, 100));  // not a probe
  acc.addProbe(1);
  acc.addProbe(2);
  acc.addProbe(3);  // no counts: not a pair
  const ev::MatchTally t = acc.tally("ratio");
  EXPECT_EQ(t.pairs, 2);
  EXPECT_EQ(t.counts.features, 16);
  EXPECT_EQ(t.counts.success, 6);
  EXPECT_EQ(t.counts.no_match, 7);
  EXPECT_EQ(t.counts.wrong, 3);
  EXPECT_EQ(t.counts.repeatable, 10);
  // avg 16 / 2 = 8; success 6/16, no match 7/16, wrong 3/16, repeatable 10/16, success of repeatable 6/10.
  EXPECT_EQ(acc.block("ratio").dump(),
            "{\n"
            "  \"pairs\": 2,\n"
            "  \"avg_features\": 8,\n"
            "  \"success_rate\": 0.375,\n"
            "  \"no_match_rate\": 0.4375,\n"
            "  \"wrong_match_rate\": 0.1875,\n"
            "  \"repeatable_rate\": 0.625,\n"
            "  \"success_of_repeatable_rate\": 0.6,\n"
            "  \"matcher\": \"ratio\",\n"
            "  \"tolerance_px\": 3,\n"
            "  \"by_matcher\": {\n"
            "    \"ratio\": {\n"
            "      \"pairs\": 2,\n"
            "      \"avg_features\": 8,\n"
            "      \"success_rate\": 0.375,\n"
            "      \"no_match_rate\": 0.4375,\n"
            "      \"wrong_match_rate\": 0.1875,\n"
            "      \"repeatable_rate\": 0.625,\n"
            "      \"success_of_repeatable_rate\": 0.6\n"
            "    }\n"
            "  }\n"
            "}\n");
}

TEST(SiftMatchingAccumulator, NoPairsGiveNullRatesNotZero) {
  ev::SiftMatchingAccumulator acc(3.0);
  acc.addProbe(1);
  EXPECT_FALSE(acc.hasData());
  acc.addCounts("plain", 1, counts(0, 0, 0, 0, 0));
  EXPECT_TRUE(acc.hasData());
  const std::string dump = acc.block("ratio").dump();
  EXPECT_NE(dump.find("\"pairs\": 0,\n  \"avg_features\": null,\n  \"success_rate\": null"), std::string::npos) << dump;
}

TEST(SiftMatchingAccumulator, WritesTheRatesAtEachToleranceBesideTheHeadline) {
  ev::SiftMatchingAccumulator acc(3.0, {1.0, 2.0, 3.0});
  acc.addProbe(1);
  acc.addProbe(2);
  // Probe 1: one hand feature matched 1.5 px off: wrong at 1 px, right at 2 and 3 px. Probe 2: one never matched.
  const ev::HandMatchCounts right = counts(1, 1, 0, 0, 1), wrong = counts(1, 0, 0, 1, 0), none = counts(1, 0, 1, 0, 1);
  acc.addCounts("ratio", 1, right, {wrong, right, right});
  acc.addCounts("ratio", 2, none, {none, none, none});
  EXPECT_THROW(acc.addCounts("ratio", 3, right, {right}), std::invalid_argument);  // one count per tolerance
  const ev::MatchTally t = acc.tally("ratio");
  ASSERT_EQ(t.at.size(), 3u);
  EXPECT_EQ(t.at[0].wrong, 1);
  EXPECT_EQ(t.at[1].success, 1);
  const std::string dump = acc.block("ratio").dump();
  const char* at_px =
      "  \"at_px\": {\n"
      "    \"1\": {\n"
      "      \"success_rate\": 0,\n"
      "      \"no_match_rate\": 0.5,\n"
      "      \"wrong_match_rate\": 0.5,\n"
      "      \"repeatable_rate\": 0.5\n"
      "    },\n"
      "    \"2\": {\n"
      "      \"success_rate\": 0.5,\n"
      "      \"no_match_rate\": 0.5,\n"
      "      \"wrong_match_rate\": 0,\n"
      "      \"repeatable_rate\": 1\n"
      "    },\n"
      "    \"3\": {\n"
      "      \"success_rate\": 0.5,\n"
      "      \"no_match_rate\": 0.5,\n"
      "      \"wrong_match_rate\": 0,\n"
      "      \"repeatable_rate\": 1\n"
      "    }\n"
      "  },\n"
      "  \"matcher\": \"ratio\",\n"
      "  \"tolerance_px\": 3,\n";
  EXPECT_NE(dump.find(at_px), std::string::npos) << dump;
  EXPECT_NE(dump.find("\"by_matcher\": {\n    \"ratio\": {"), std::string::npos) << dump;
  EXPECT_NE(dump.find("      \"at_px\": {\n        \"1\": {\n"), std::string::npos) << dump;  // by_matcher too
}

TEST(SiftMatchingAccumulator, KeysOfFractionalTolerances) {
  ev::SiftMatchingAccumulator acc(3.0, {0.5, 1.5});
  acc.addProbe(1);
  acc.addCounts("ratio", 1, counts(1, 1, 0, 0, 1), {counts(1, 0, 0, 1, 0), counts(1, 1, 0, 0, 1)});
  const std::string dump = acc.block("ratio").dump();
  EXPECT_NE(dump.find("\"0.5\": {"), std::string::npos) << dump;
  EXPECT_NE(dump.find("\"1.5\": {"), std::string::npos) << dump;
}
