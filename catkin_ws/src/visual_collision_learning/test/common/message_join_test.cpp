#include "visual_collision_learning/common/message_join.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace vcl = visual_collision_learning;

namespace {

/// A body (part 0) and a step (part 1) by command id, as the evaluator joins them.
using Join = vcl::KeyedJoin<int, std::string, int>;

}  // namespace

TEST(KeyedJoin, OutOfOrderPartsAreReportedOnceWhenComplete) {
  std::vector<std::pair<int, std::string>> reports;
  Join join(8, vcl::JoinRetention::kRelease, [&](int key, const Join::Record& r) {
    reports.emplace_back(key, r.get<0>() + "/" + std::to_string(r.get<1>()));
  });
  join.put<1>(7, 70);     // the step of 7 first
  join.put<0>(5, "b5");   // the body of 5, whose step never comes
  EXPECT_TRUE(reports.empty());
  join.put<0>(7, "b7");
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].first, 7);
  EXPECT_EQ(reports[0].second, "b7/70");
  // Released: only 5 is left, incomplete.
  EXPECT_EQ(join.size(), 1u);
  EXPECT_EQ(join.find(7), nullptr);
  ASSERT_NE(join.find(5), nullptr);
  EXPECT_TRUE(join.find(5)->has<0>());
  EXPECT_FALSE(join.find(5)->has<1>());
  EXPECT_EQ(join.completed(), 1u);
}

TEST(KeyedJoin, WaitersRunWhenTheirPartsArriveAndKeptRecordsStay) {
  Join join(8, vcl::JoinRetention::kKeep);
  std::vector<std::string> runs;
  join.whenPresent<1>(3, [&](int key, const Join::Record& r) { runs.push_back(std::to_string(key) + ":" + std::to_string(r.get<1>())); });
  join.put<0>(3, "x");  // not the part waited for
  EXPECT_TRUE(runs.empty());
  join.put<1>(3, 30);
  ASSERT_EQ(runs, std::vector<std::string>{"3:30"});
  // Kept: a later waiter on the complete record runs at once; waiters run once.
  join.whenComplete(3, [&](int, const Join::Record& r) { runs.push_back(r.get<0>()); });
  join.put<1>(3, 31);
  EXPECT_EQ(runs, (std::vector<std::string>{"3:30", "x"}));
  ASSERT_NE(join.find(3), nullptr);
  EXPECT_EQ(join.find(3)->get<1>(), 31);
  EXPECT_EQ(join.droppedWaiters(), 0u);
}

TEST(KeyedJoin, EvictsTheSmallestKeyBeyondCapacityAndCountsWhatItLost) {
  Join join(2, vcl::JoinRetention::kKeep);
  int runs = 0;
  join.put<0>(10, "a");
  join.whenPresent<1>(10, [&](int, const Join::Record&) { ++runs; });
  join.put<0>(20, "b");
  join.put<1>(20, 2);   // complete and kept
  join.put<0>(30, "c");  // third record: 10 (incomplete, one waiter) goes
  EXPECT_EQ(join.size(), 2u);
  EXPECT_EQ(join.find(10), nullptr);
  EXPECT_EQ(join.evicted(), 1u);
  EXPECT_EQ(join.droppedWaiters(), 1u);
  join.put<1>(10, 1);  // too late: 10 is older than all held, so it is evicted at once
  EXPECT_EQ(runs, 0);
  EXPECT_EQ(join.find(10), nullptr);
  EXPECT_EQ(join.evicted(), 2u);
  join.whenPresent<0>(5, [&](int, const Join::Record&) { ++runs; });  // a waiter on an old key is dropped
  EXPECT_EQ(join.droppedWaiters(), 2u);
  join.put<0>(40, "d");  // 20 was complete: aging out, not a loss
  EXPECT_EQ(join.find(20), nullptr);
  EXPECT_EQ(join.evicted(), 2u);
  EXPECT_EQ(runs, 0);
}

TEST(KeyedJoin, ADuplicatePartReplacesTheEarlierAndIsCounted) {
  std::vector<std::string> reports;
  Join join(8, vcl::JoinRetention::kKeep, [&](int, const Join::Record& r) { reports.push_back(r.get<0>()); });
  join.put<0>(1, "first");
  join.put<0>(1, "second");
  join.put<1>(1, 10);
  EXPECT_EQ(reports, std::vector<std::string>{"second"});
  join.put<1>(1, 11);  // the record is reported once only
  EXPECT_EQ(reports.size(), 1u);
  EXPECT_EQ(join.duplicates(), 2u);
  EXPECT_EQ(join.find(1)->get<1>(), 11);

  Join released(8, vcl::JoinRetention::kRelease, [&](int, const Join::Record& r) { reports.push_back(r.get<0>()); });
  released.put<0>(1, "a");
  released.put<1>(1, 1);
  released.put<0>(1, "again");  // after its report, the same key starts a new record
  EXPECT_EQ(reports.size(), 2u);
  EXPECT_EQ(released.size(), 1u);
  EXPECT_EQ(released.duplicates(), 0u);
}

TEST(KeyedJoin, CallbacksMayWaitOnAnotherKeyOfTheSameJoin) {
  // The matches of a frame pair: wait for the after frame, then for the before frame.
  Join join(8, vcl::JoinRetention::kKeep);
  std::string judged;
  join.whenComplete(2, [&](int, const Join::Record& after) {
    join.whenComplete(1, [&, after](int, const Join::Record& before) { judged = before.get<0>() + ">" + after.get<0>(); });
  });
  join.put<0>(2, "after");
  join.put<1>(2, 0);  // the after frame is complete; the before frame not yet there
  EXPECT_EQ(judged, "");
  join.put<1>(1, 0);
  join.put<0>(1, "before");
  EXPECT_EQ(judged, "before>after");
}

TEST(KeyedJoin, RefusesZeroCapacityAndAbsentParts) {
  EXPECT_THROW(Join(0, vcl::JoinRetention::kKeep), std::invalid_argument);
  Join join(1, vcl::JoinRetention::kKeep);
  join.put<0>(1, "x");
  EXPECT_THROW(join.find(1)->get<1>(), std::logic_error);
  EXPECT_FALSE(join.find(1)->complete());
}
