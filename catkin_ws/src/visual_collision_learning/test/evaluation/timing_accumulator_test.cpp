#include "visual_collision_learning/evaluation/timing_accumulator.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace ev = visual_collision_learning::evaluation;

namespace {

/// [s] -> [ns], exact for the millisecond stamps used here.
std::int64_t ns(double s) { return static_cast<std::int64_t>(s * 1000.0 + 0.5) * 1000000; }

ev::FrameTiming frame(double stamp_s, double sift_ms, std::uint32_t workers = 2, double processing_ms = 0) {
  return {ns(stamp_s), processing_ms, sift_ms, workers};
}

ev::CommandTiming relative(double stamp_s) { return {ns(stamp_s), true}; }
ev::CommandTiming absolute(double stamp_s) { return {ns(stamp_s), false}; }

/// One key of the block, as metrics.json writes it.
std::string at(const ev::TimingAccumulator& t, double wall_s, const std::string& key) {
  return t.block(wall_s)[key].dump();
}

}  // namespace

TEST(TimingAccumulator, MediansOfTheStagesAndTheLastReportOfEachPhase) {
  ev::TimingAccumulator t;
  t.setCores(2);
  // Stamped 0: before any phase. Workers 0, as in bags from before the field: one worker.
  t.addFrame(frame(0, 8, 0, 10));
  t.addFrame(frame(0, 10, 0, 20));
  t.addFrame(frame(0, 9, 0, 12));
  t.addBodyDetection(3);
  t.addBodyDetection(5);
  t.addPhase("jacobian_learning", 2.5, 10, ns(100));
  t.addPhase("body_acquisition", 1, 3, ns(50));
  t.addPhase("jacobian_learning", 3.5, 12, ns(104));
  // Medians: SIFT + message 12 ms, body 5 ms (upper of 3 and 5), bare SIFT 9 ms; 17 / 9 = 1.88889.
  // 3 frames in 40 s: 0.075 /s; floor min(1 worker, 2 cores) * 1000 / 9 ms = 111.111 /s; 0.075 / 111.111 = 0.000675.
  EXPECT_EQ(t.block(40).dump(),
            "{\n"
            "  \"wall_s\": 40,\n"
            "  \"frames\": 3,\n"
            "  \"feature_extraction_ms\": 12,\n"
            "  \"body_detection_ms\": 5,\n"
            "  \"pipeline_ms\": 17,\n"
            "  \"bare_sift_ms\": 9,\n"
            "  \"pipeline_to_sift_ratio\": 1.88889,\n"
            "  \"frames_per_s\": 0.075,\n"
            "  \"workers\": 1,\n"
            "  \"cores\": 2,\n"
            "  \"sift_floor_frames_per_s\": 111.111,\n"
            "  \"frame_rate_to_sift_floor\": 0.000675,\n"
            "  \"closed_loop\": {\n"
            "    \"steps\": 0,\n"
            "    \"median_ms\": null,\n"
            "    \"p90_ms\": null,\n"
            "    \"bare_sift_ms\": null,\n"
            "    \"latency_to_sift_ratio\": null\n"
            "  },\n"
            "  \"phases\": {\n"
            "    \"body_acquisition\": {\n"
            "      \"wall_s\": 1,\n"
            "      \"commands\": 3,\n"
            "      \"frames\": 0,\n"
            "      \"frames_per_s\": 0\n"
            "    },\n"
            "    \"jacobian_learning\": {\n"
            "      \"wall_s\": 3.5,\n"
            "      \"commands\": 12,\n"
            "      \"frames\": 0,\n"
            "      \"frames_per_s\": 0\n"
            "    }\n"
            "  }\n"
            "}\n");
}

TEST(TimingAccumulator, APhaseHasTheFramesRenderedInItsWindow) {
  ev::TimingAccumulator t;
  t.addPhase("body_acquisition", 2, 8, ns(10));    // [8, 10] s
  t.addPhase("jacobian_learning", 4, 20, ns(15));  // [11, 15] s
  for (double s : {7.999, 8.0, 9.0, 10.0, 10.5, 11.5, 12.0, 15.0, 15.001}) t.addFrame(frame(s, 100));
  // body_acquisition: 8, 9, 10 (both ends in) -> 3 frames in 2 s; jacobian_learning: 11.5, 12, 15 -> 3 in 4 s.
  // 7.999 (warm-up), 10.5 (between the phases) and 15.001 (after) are the run's only.
  EXPECT_EQ(at(t, 20, "phases"),
            "{\n"
            "  \"body_acquisition\": {\n"
            "    \"wall_s\": 2,\n"
            "    \"commands\": 8,\n"
            "    \"frames\": 3,\n"
            "    \"frames_per_s\": 1.5\n"
            "  },\n"
            "  \"jacobian_learning\": {\n"
            "    \"wall_s\": 4,\n"
            "    \"commands\": 20,\n"
            "    \"frames\": 3,\n"
            "    \"frames_per_s\": 0.75\n"
            "  }\n"
            "}\n");
  EXPECT_EQ(at(t, 20, "frames"), "9\n");
  EXPECT_EQ(at(t, 20, "frames_per_s"), "0.45\n");
}

TEST(TimingAccumulator, TheSiftFloorBusiesAsManyWorkersAsTheCoresAllow) {
  ev::TimingAccumulator t;
  for (double sift_ms : {60.0, 40.0, 50.0}) t.addFrame(frame(0, sift_ms, 4));  // median 50 ms
  EXPECT_EQ(at(t, 1, "cores"), "null\n");
  EXPECT_EQ(at(t, 1, "sift_floor_frames_per_s"), "80\n");  // cores unknown: 4 workers * 1000 / 50
  t.setCores(2);
  EXPECT_EQ(at(t, 1, "workers"), "4\n");
  EXPECT_EQ(at(t, 1, "sift_floor_frames_per_s"), "40\n");  // min(4, 2) * 1000 / 50
  // 3 frames in 0.09375 s: 32 /s, 0.8 of the floor.
  EXPECT_EQ(at(t, 0.09375, "frames_per_s"), "32\n");
  EXPECT_EQ(at(t, 0.09375, "frame_rate_to_sift_floor"), "0.8\n");
}

TEST(TimingAccumulator, WorkersAreTheMostAnyFrameReportedAndZeroIsOne) {
  ev::TimingAccumulator t;
  t.setCores(8);
  t.addFrame(frame(0, 50, 0));
  EXPECT_EQ(at(t, 1, "workers"), "1\n");
  EXPECT_EQ(at(t, 1, "sift_floor_frames_per_s"), "20\n");  // 1 * 1000 / 50
  t.addFrame(frame(0, 50, 3));
  t.addFrame(frame(0, 50, 2));
  EXPECT_EQ(at(t, 1, "workers"), "3\n");
  EXPECT_EQ(at(t, 1, "sift_floor_frames_per_s"), "60\n");
}

TEST(TimingAccumulator, AClosedLoopStepRunsFromOneRelativeCommandToTheNextOfTheSameGoal) {
  ev::TimingAccumulator t;
  t.addPhase("jacobian_learning", 10, 2, ns(10));  // [0, 10] s: open loop, its commands are no steps
  t.addPhase("reaching", 9.5, 9, ns(20));          // [10.5, 20] s
  t.addPhase("avoidance", 9.5, 4, ns(30));         // [20.5, 30] s
  // Out of order on purpose: the planner and the driver publish on their own, the evaluator sorts by stamp.
  for (const ev::CommandTiming& c :
       {relative(11.7), absolute(11.0), relative(11.5), relative(12.0),  // reaching goal 1: 200, 300 ms
        relative(13.35), absolute(13.0), relative(13.1), relative(13.45),  // goal 2: 250, 100 ms
        absolute(19.0), relative(19.9),  // goal 3: one command, no step; and nothing from it to the next phase
        relative(20.6), absolute(21.0), relative(21.2), relative(21.6),  // avoidance: 400 ms after its ABSOLUTE
        relative(1.0), relative(1.1), relative(10.2)}) {  // jacobian_learning, and one between the phases
    t.addCommand(c);
  }
  t.addFrame(frame(5, 300));
  t.addFrame(frame(6, 300));
  t.addFrame(frame(7, 300));
  t.addFrame(frame(11.6, 200));
  t.addFrame(frame(13.2, 180));
  t.addFrame(frame(21.3, 200));
  // Steps 200, 300, 250, 100, 400 ms: upper median 250, p90 sorted[floor(0.9 * 5)] = 400. The closed-loop frames'
  // bare SIFT: 180, 200, 200 -> 200 ms; 250 / 200 = 1.25. The run's bare SIFT (all six frames): 300 ms.
  EXPECT_EQ(at(t, 30, "closed_loop"),
            "{\n"
            "  \"steps\": 5,\n"
            "  \"median_ms\": 250,\n"
            "  \"p90_ms\": 400,\n"
            "  \"bare_sift_ms\": 200,\n"
            "  \"latency_to_sift_ratio\": 1.25\n"
            "}\n");
  EXPECT_EQ(at(t, 30, "bare_sift_ms"), "300\n");
}

TEST(TimingAccumulator, CommandsWithoutAClosedLoopPhaseAreNoSteps) {
  ev::TimingAccumulator t;
  for (double s : {1.0, 1.2, 1.4}) t.addCommand(relative(s));  // no phase done yet: no window holds them
  t.addPhase("body_acquisition", 2, 3, ns(2));  // an open-loop phase holds them: still none
  EXPECT_EQ(at(t, 2, "closed_loop"),
            "{\n"
            "  \"steps\": 0,\n"
            "  \"median_ms\": null,\n"
            "  \"p90_ms\": null,\n"
            "  \"bare_sift_ms\": null,\n"
            "  \"latency_to_sift_ratio\": null\n"
            "}\n");
}

TEST(TimingAccumulator, NoDataGivesNullsAndNoNaN) {
  ev::TimingAccumulator t;
  t.addPhase("reaching", 0, 0, ns(1));  // done at once: no frames in no time
  const std::string dump = t.block(0).dump();
  EXPECT_EQ(dump.find("nan"), std::string::npos) << dump;
  EXPECT_EQ(dump.find("inf"), std::string::npos) << dump;
  EXPECT_EQ(dump,
            "{\n"
            "  \"wall_s\": 0,\n"
            "  \"frames\": 0,\n"
            "  \"feature_extraction_ms\": null,\n"
            "  \"body_detection_ms\": null,\n"
            "  \"pipeline_ms\": null,\n"
            "  \"bare_sift_ms\": null,\n"
            "  \"pipeline_to_sift_ratio\": null,\n"
            "  \"frames_per_s\": null,\n"
            "  \"workers\": null,\n"
            "  \"cores\": null,\n"
            "  \"sift_floor_frames_per_s\": null,\n"
            "  \"frame_rate_to_sift_floor\": null,\n"
            "  \"closed_loop\": {\n"
            "    \"steps\": 0,\n"
            "    \"median_ms\": null,\n"
            "    \"p90_ms\": null,\n"
            "    \"bare_sift_ms\": null,\n"
            "    \"latency_to_sift_ratio\": null\n"
            "  },\n"
            "  \"phases\": {\n"
            "    \"reaching\": {\n"
            "      \"wall_s\": 0,\n"
            "      \"commands\": 0,\n"
            "      \"frames\": 0,\n"
            "      \"frames_per_s\": null\n"
            "    }\n"
            "  }\n"
            "}\n");
}
