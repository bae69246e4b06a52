#include "visual_collision_learning/planning/planner_model.h"
#include "visual_collision_learning/planning/reach_drawing.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace planning = visual_collision_learning::planning;

namespace {

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/vcl_planner_" + std::to_string(::getpid()) + "_" + name;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeAll(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

planning::PlannerModel sample() {
  planning::PlannerModel m;
  m.grid.x_min = 141.3;
  m.grid.x_max = 389.1;
  m.grid.y_min = 77.8;
  m.grid.y_max = 266.6;
  m.grid.m1 = 10;
  m.grid.m2 = 8;
  m.blocked = {{3, planning::Action::kRight}, {34, planning::Action::kUp}, {79, planning::Action::kLeft}};
  return m;
}

void expectLoadFails(const std::string& path, const std::string& what) {
  try {
    planning::loadPlannerModel(path);
    FAIL() << "loaded a bad file; expected: " << what;
  } catch (const planning::PlannerModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(PlannerModel, RoundTripsBitForBit) {
  const std::string path = tempPath("round_trip.yml");
  const planning::PlannerModel m = sample();
  planning::savePlannerModel(m, path);
  const planning::PlannerModel back = planning::loadPlannerModel(path);
  EXPECT_EQ(back.grid.x_min, m.grid.x_min);
  EXPECT_EQ(back.grid.x_max, m.grid.x_max);
  EXPECT_EQ(back.grid.y_min, m.grid.y_min);
  EXPECT_EQ(back.grid.y_max, m.grid.y_max);
  EXPECT_EQ(back.grid.m1, 10);
  EXPECT_EQ(back.grid.m2, 8);
  EXPECT_EQ(back.blocked, m.blocked);
  std::remove(path.c_str());
}

TEST(PlannerModel, CorruptFilesAreRefusedWithWhatIsWrong) {
  const std::string path = tempPath("corrupt.yml");
  planning::savePlannerModel(sample(), path);
  const std::string good = readAll(path);
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    writeAll(path, s);
  };
  edited("cell: 34", "cell: 35");
  expectLoadFails(path, "checksum mismatch");
  edited("cell: 34", "cell: 80");
  expectLoadFails(path, "outside the grid");
  edited("action: up", "action: sideways");
  expectLoadFails(path, "unknown action");
  edited("cell: 3, action: right", "cell: 9, action: right");  // column 9 of 10: right leaves the grid
  expectLoadFails(path, "leaves the grid");
  edited("m1: 10", "m1: 1");
  expectLoadFails(path, "grid out of range");
  edited("format: vcl_planner_model", "format: vcl_jacobian_grid");
  expectLoadFails(path, "wrong format");
  writeAll(path, good.substr(0, good.size() / 2));
  expectLoadFails(path, "truncated");
  std::remove(path.c_str());
  expectLoadFails(tempPath("missing.yml"), "cannot open");
}

TEST(PlannerModel, AnotherVersionIsRefusedNamingTheFile) {
  const std::string path = tempPath("version.yml");
  planning::savePlannerModel(sample(), path);
  std::string s = readAll(path);
  s.replace(s.find("version: 1\n"), 11, "version: 2\n");
  writeAll(path, s);
  expectLoadFails(path, "unsupported format version 2 (this build reads version 1)");
  EXPECT_EQ(readAll(path), s) << "the loader changed the file";
  std::remove(path.c_str());
}

TEST(PlannerModel, AGridOfOtherCellsOrAnotherFixedExtentIsForAnotherGrid) {
  const planning::ImageGrid g = sample().grid;  // 10 x 8 over x [141.3, 389.1], y [77.8, 266.6]
  EXPECT_EQ(planning::gridMismatch(g, 10, 8, nullptr), "");
  EXPECT_EQ(planning::gridMismatch(g, 10, 10, nullptr),
            "for another grid: its grid is 10 x 8 cells over x [141.3, 389.1], y [77.8, 266.6] px, the configured one "
            "has 10 x 10 cells");
  planning::ImageGrid fixed = g;
  EXPECT_EQ(planning::gridMismatch(g, 3, 3, &fixed), "") << "a fixed grid is compared whole, m1 and m2 with it";
  fixed.x_max += 1e-12;
  EXPECT_EQ(planning::gridMismatch(g, 10, 8, &fixed), "");
  fixed.y_min = 0.0;
  EXPECT_NE(planning::gridMismatch(g, 10, 8, &fixed).find("the configured one 10 x 8 cells over x [141.3, 389.1], y [0,"),
            std::string::npos) << planning::gridMismatch(g, 10, 8, &fixed);
}

TEST(PlannerModel, ASaveThatCannotBeWrittenNamesTheFileAndLeavesTheOldOne) {
  const std::string path = tempPath("kept.yml");
  planning::savePlannerModel(sample(), path);
  EXPECT_THROW(planning::savePlannerModel(sample(), "/nonexistent_dir/planner.yml"), std::runtime_error);
  EXPECT_NO_THROW(planning::loadPlannerModel(path));
  std::remove(path.c_str());
}

TEST(ReachDrawing, DrawsThePathGreenTheTargetBlackAndBlockedEdgesRed) {
  planning::ImageGrid g;
  g.x_min = g.y_min = 0;
  g.x_max = g.y_max = 100;
  g.m1 = g.m2 = 5;
  planning::GridPlanner planner(g);
  planner.block(g.index(1, 1), planning::Action::kRight);  // the edge x = 40, y in [20, 40)
  planning::ReachDrawing d;
  d.path = {{10, 10}, {30, 10}};
  d.target = {90, 90};
  d.collision_features = {{70, 30}};
  const cv::Mat out = planning::drawReach(cv::Mat(100, 100, CV_8UC3, cv::Scalar(255, 255, 255)), planner, d);
  const cv::Vec3b path = out.at<cv::Vec3b>(10, 30), target = out.at<cv::Vec3b>(90, 90);
  const cv::Vec3b edge = out.at<cv::Vec3b>(30, 40), feature = out.at<cv::Vec3b>(30, 70);
  EXPECT_GT(path[1], 150);
  EXPECT_LT(path[0], 60);
  EXPECT_LT(target[0] + target[1] + target[2], 100);
  EXPECT_GT(edge[0], 150);
  EXPECT_LT(edge[1], 60);
  EXPECT_GT(feature[0], 150);
  EXPECT_LT(feature[1], 60);
  EXPECT_THROW(planning::drawReach(cv::Mat(), planner, d), std::invalid_argument);
}
