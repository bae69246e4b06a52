#include "visual_collision_learning/evaluation/sift_matching_accumulator.h"

#include <gtest/gtest.h>

#include <cmath>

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
