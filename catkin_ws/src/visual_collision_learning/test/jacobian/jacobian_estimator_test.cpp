#include "visual_collision_learning/jacobian/jacobian_estimator.h"

#include "visual_collision_learning/jacobian/config_error.h"
#include "visual_collision_learning/jacobian/jacobian_grid_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace jac = visual_collision_learning::jacobian;
namespace fs = std::filesystem;

namespace {

/// 3 x 3 nodes at 0, 1, 2 rad on both joints; assign tolerance 0.25 rad (exact in binary), 3 samples per cell,
/// commands up to 0.5 rad.
jac::JacobianEstimatorConfig smallConfig() {
  jac::JacobianEstimatorConfig c;
  c.grid.n1 = 3;
  c.grid.n2 = 3;
  c.grid.q_min = Eigen::Vector2d(0.0, 0.0);
  c.grid.q_max = Eigen::Vector2d(2.0, 2.0);
  c.assign_tolerance_rad = 0.25;
  c.min_samples = 3;
  c.max_joint_step_rad = 0.5;  // the tests move by up to 0.2 rad, and 2.2 - 2.0 > 0.2 in binary
  return c;
}

/// J = [100 20; -30 50] px/rad, the body's motion for every probe of these tests.
Eigen::Matrix2d trueJ() {
  Eigen::Matrix2d J;
  J << 100.0, 20.0, -30.0, 50.0;
  return J;
}

/// One probe from q by dq, with the body moving by J dq.
jac::JacobianLearnResult probe(jac::JacobianEstimator& e, const Eigen::Vector2d& q, const Eigen::Vector2d& dq,
                               const Eigen::Matrix2d& J = trueJ(),
                               const Eigen::Vector2d& position = Eigen::Vector2d(320.0, 240.0)) {
  return e.learn(q, q + dq, J * dq, position);
}

/// The paper's three test moves (one per joint and one diagonal) at node (i, j): its cell becomes valid.
void fillNode(jac::JacobianEstimator& e, int i, int j, const Eigen::Matrix2d& J = trueJ()) {
  const Eigen::Vector2d q(i, j);
  probe(e, q, Eigen::Vector2d(0.1, 0.0), J);
  probe(e, q, Eigen::Vector2d(0.0, 0.1), J);
  probe(e, q, Eigen::Vector2d(0.1, 0.1), J);
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class JacobianEstimatorFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vcl_jacobian_estimator_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST(JacobianEstimator, ConfigOutOfRangeNamesTheParameter) {
  jac::JacobianEstimatorConfig c = smallConfig();
  c.assign_tolerance_rad = 0.5;  // the upper bound is excluded
  try {
    jac::JacobianEstimator e(c);
    FAIL() << "no exception";
  } catch (const jac::ConfigError& error) {
    EXPECT_EQ(error.parameter(), "jacobian_estimator.assign_tolerance");
  }
  c = smallConfig();
  c.min_samples = 1;
  EXPECT_THROW(jac::JacobianEstimator{c}, jac::ConfigError);
  c = smallConfig();
  c.grid.n1 = 1;
  try {
    jac::JacobianEstimator e(c);
    FAIL() << "no exception";
  } catch (const jac::ConfigError& error) {
    EXPECT_EQ(error.parameter(), "jacobian_grid.n1");
  }
  c = smallConfig();
  c.online.alpha = 1.5;
  EXPECT_THROW(jac::JacobianEstimator{c}, jac::ConfigError);
  c = smallConfig();
  c.max_joint_step_rad = 0.0;
  try {
    jac::JacobianEstimator e(c);
    FAIL() << "no exception";
  } catch (const jac::ConfigError& error) {
    EXPECT_EQ(error.parameter(), "jacobian_estimator.max_joint_step");
  }
  EXPECT_NO_THROW(jac::JacobianEstimator{smallConfig()});
}

TEST(JacobianEstimator, StartsEmpty) {
  const jac::JacobianEstimator e(smallConfig());
  EXPECT_EQ(e.grid().spec().cellCount(), 9);
  EXPECT_EQ(e.grid().validCellCount(), 0);
  EXPECT_EQ(e.online(), nullptr);
  EXPECT_FALSE(e.dirty());
  EXPECT_TRUE(e.arrows().empty());
  ASSERT_EQ(e.nodePixels().size(), 9u);
  EXPECT_FALSE(e.nodePixels()[4].allFinite());
}

TEST(JacobianEstimator, SampleGoesToTheNearestNodeWithinTheTolerance) {
  jac::JacobianEstimator e(smallConfig());
  // 0.25 rad off node (1, 1) on q1: at the tolerance, so it belongs to the node.
  const jac::JacobianLearnResult on = probe(e, Eigen::Vector2d(1.25, 1.0), Eigen::Vector2d(0.125, 0.0));
  EXPECT_TRUE(on.sample);
  EXPECT_TRUE(on.prediction.assigned);
  EXPECT_EQ(on.node, Eigen::Vector2i(1, 1));
  EXPECT_FALSE(on.cell_estimated);
  ASSERT_EQ(e.nodeDq(4).size(), 1u);
  EXPECT_EQ(e.nodeDq(4)[0], Eigen::Vector2d(0.125, 0.0));  // 1.375 - 1.25, exact in binary
  EXPECT_EQ(e.nodeDx(4)[0], Eigen::Vector2d(12.5, -3.75));
  // 0.375 rad off the same node: nearest to it, but beyond the tolerance.
  const jac::JacobianLearnResult off = probe(e, Eigen::Vector2d(1.0, 0.625), Eigen::Vector2d(0.1, 0.0));
  EXPECT_TRUE(off.sample);
  EXPECT_FALSE(off.prediction.assigned);
  EXPECT_EQ(off.node, Eigen::Vector2i(-1, -1));
  EXPECT_FALSE(off.online_updated);  // no online copy: disabled
  EXPECT_EQ(e.nodeDq(4).size(), 1u);
  for (int k = 0; k < 9; ++k) {
    if (k == 4) continue;
    EXPECT_TRUE(e.nodeDq(k).empty()) << k;
  }
  EXPECT_THROW(e.nodeDq(9), std::out_of_range);
}

TEST(JacobianEstimator, CommandThatDidNotMoveIsNoSample) {
  jac::JacobianEstimator e(smallConfig());
  const Eigen::Vector2d q(1.0, 1.0);
  const jac::JacobianLearnResult r = e.learn(q, q, Eigen::Vector2d(5.0, 5.0), Eigen::Vector2d(1.0, 2.0));
  EXPECT_FALSE(r.sample);
  EXPECT_FALSE(r.prediction.assigned);
  EXPECT_TRUE(e.nodeDq(4).empty());
  EXPECT_FALSE(e.nodePixels()[4].allFinite());
  // 1e-10 rad is below the 1e-9 rad of a move; 1e-8 rad is a move.
  EXPECT_FALSE(e.learn(q, q + Eigen::Vector2d(1e-10, 0.0), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()).sample);
  EXPECT_TRUE(e.learn(q, q + Eigen::Vector2d(1e-8, 0.0), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()).sample);
}

TEST(JacobianEstimator, RepositioningMoveIsNoSample) {
  jac::JacobianEstimatorConfig c = smallConfig();
  c.max_joint_step_rad = 0.2;
  jac::JacobianEstimator e(c);
  const Eigen::Vector2d q(1.0, 1.0);
  // A tracked body is seen across every command; one that moves a joint by more than 0.2 rad is no test move.
  EXPECT_FALSE(probe(e, q, Eigen::Vector2d(0.0, -0.25)).sample);
  EXPECT_TRUE(e.nodeDq(4).empty());
  EXPECT_TRUE(probe(e, q, Eigen::Vector2d(0.0, -0.2)).sample);
  EXPECT_EQ(e.nodeDq(4).size(), 1u);
}

TEST(JacobianEstimator, CellIsEstimatedOnceItHoldsMinSamplesAndReestimatedAfterwards) {
  jac::JacobianEstimator e(smallConfig());
  const Eigen::Vector2d q(1.0, 1.0);
  EXPECT_FALSE(probe(e, q, Eigen::Vector2d(0.1, 0.0)).cell_estimated);
  EXPECT_FALSE(probe(e, q, Eigen::Vector2d(0.0, 0.1)).cell_estimated);
  EXPECT_FALSE(e.grid().cell(1, 1).valid);
  EXPECT_FALSE(e.dirty());
  const jac::JacobianLearnResult third = probe(e, q, Eigen::Vector2d(0.1, 0.1));
  ASSERT_TRUE(third.cell_estimated);
  EXPECT_TRUE(third.estimate.valid);
  // The prediction was made before the cell was learnt: no valid cell then.
  EXPECT_TRUE(std::isnan(third.prediction.dx_batch[0]));
  EXPECT_TRUE(std::isnan(third.prediction.dx_online[0]));
  EXPECT_EQ(third.prediction.dx_observed, Eigen::Vector2d(12.0, 2.0));
  const jac::JacobianCell& cell = e.grid().cell(1, 1);
  EXPECT_TRUE(cell.valid);
  EXPECT_EQ(cell.samples, 3);
  EXPECT_LT((cell.J - trueJ()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_TRUE(e.dirty());
  // The fourth probe is predicted by that cell: J (0.2, -0.1) = (100 * 0.2 - 20 * 0.1, -30 * 0.2 - 50 * 0.1).
  const jac::JacobianLearnResult fourth = probe(e, q, Eigen::Vector2d(0.2, -0.1));
  EXPECT_NEAR(fourth.prediction.dx_batch[0], 18.0, 1e-9);
  EXPECT_NEAR(fourth.prediction.dx_batch[1], -11.0, 1e-9);
  EXPECT_EQ(fourth.prediction.q, q);
  EXPECT_NEAR(fourth.prediction.dq[0], 0.2, 1e-15);
  EXPECT_TRUE(fourth.cell_estimated);
  EXPECT_EQ(e.grid().cell(1, 1).samples, 4);
}

TEST(JacobianEstimator, InvalidEstimateCarriesItsReason) {
  jac::JacobianEstimator e(smallConfig());
  const Eigen::Vector2d q(2.0, 0.0);
  for (double step : {0.1, 0.2}) probe(e, q, Eigen::Vector2d(step, 0.0));
  const jac::JacobianLearnResult r = probe(e, q, Eigen::Vector2d(-0.1, 0.0));  // all three along q1
  ASSERT_TRUE(r.cell_estimated);
  EXPECT_FALSE(r.estimate.valid);
  EXPECT_EQ(r.estimate.status, jac::CellJacobianStatus::kRankDeficient);
  EXPECT_FALSE(r.estimate.reason.empty());
  EXPECT_FALSE(e.grid().cell(2, 0).valid);
  EXPECT_EQ(e.grid().cell(2, 0).samples, 3);
  EXPECT_TRUE(e.dirty());  // the cell changed (its sample count), so the file is rewritten
}

TEST(JacobianEstimator, ValidCountIsReportedAtEachRowAndWhenComplete) {
  jac::JacobianEstimatorConfig c = smallConfig();
  c.min_samples = 2;
  jac::JacobianEstimator e(c);
  std::vector<int> reports;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector2d q(i, j);
      probe(e, q, Eigen::Vector2d(0.1, 0.0));
      const jac::JacobianLearnResult r = probe(e, q, Eigen::Vector2d(0.0, 0.1));
      ASSERT_TRUE(r.cell_estimated);
      if (r.valid_cells_report) reports.push_back(*r.valid_cells_report);
    }
  }
  EXPECT_EQ(reports, (std::vector<int>{3, 6, 9}));  // n2 = 3: a row each, then all
  // Re-estimating a cell leaves 9 valid: no new report.
  EXPECT_FALSE(probe(e, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.1, 0.1)).valid_cells_report);
}

TEST(JacobianEstimator, OnlineCopyLearnsOffNodeSamplesAndRestartsFromTheBatch) {
  jac::JacobianEstimatorConfig c = smallConfig();
  c.online_enabled = true;
  c.online.alpha = 0.5;
  c.online.mode = jac::OnlineUpdateMode::kNearest;
  jac::JacobianEstimator e(c);
  const Eigen::Matrix2d ten = 10.0 * Eigen::Matrix2d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(e.online(), nullptr);  // nothing to start from before every cell is valid
      fillNode(e, i, j, ten);
    }
  }
  ASSERT_NE(e.online(), nullptr);
  // Off node (1, 1) by 0.4 rad: predicted with J = 10 I by both grids, then learnt by the online copy alone.
  const Eigen::Vector2d q(1.4, 0.6), dq(0.1, 0.0), dx(3.0, 0.0);
  const jac::JacobianLearnResult r = e.learn(q, q + dq, dx, Eigen::Vector2d(0.0, 0.0));
  EXPECT_FALSE(r.prediction.assigned);
  EXPECT_NEAR(r.prediction.dx_batch[0], 1.0, 1e-9);
  EXPECT_NEAR(r.prediction.dx_batch[1], 0.0, 1e-9);
  EXPECT_NEAR(r.prediction.dx_online[0], 1.0, 1e-9);
  EXPECT_TRUE(r.online_updated);
  EXPECT_FALSE(r.cell_estimated);
  // Broyden, alpha 0.5: J(0, 0) += 0.5 (3 - 1) * 0.1 / 0.01 = 10, so 20; the batch cell is unchanged.
  EXPECT_NEAR(e.online()->grid().cell(1, 1).J(0, 0), 20.0, 1e-9);
  EXPECT_EQ(e.online()->grid().cell(1, 1).online_updates, 1);
  EXPECT_NEAR(e.grid().cell(1, 1).J(0, 0), 10.0, 1e-9);
  // The next prediction comes from the updated copy. q sits in the cell of nodes (1..2, 0..1) at (t, s) = (0.4, 0.6):
  // node (1, 1) weighs 0.6 * 0.6 = 0.36, so J(0, 0) = 0.64 * 10 + 0.36 * 20 = 13.6 and 13.6 * 0.1 = 1.36 px.
  const jac::JacobianLearnResult again = e.learn(q, q + dq, dx, Eigen::Vector2d(0.0, 0.0));
  EXPECT_NEAR(again.prediction.dx_online[0], 1.36, 1e-9);
  EXPECT_NEAR(again.prediction.dx_batch[0], 1.0, 1e-9);
  // Re-estimating a cell while every cell is valid restarts the copy from the batch grid.
  probe(e, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.1, 0.1), ten);
  EXPECT_NEAR(e.online()->grid().cell(1, 1).J(0, 0), 10.0, 1e-9);
  EXPECT_EQ(e.online()->grid().cell(1, 1).online_updates, 0);
}

TEST(JacobianEstimator, ArrowsStartWhereTheBodyWasFirstSeenAtTheNode) {
  jac::JacobianEstimator e(smallConfig());
  const Eigen::Vector2d q(1.0, 1.0);
  probe(e, q, Eigen::Vector2d(0.1, 0.0), trueJ(), Eigen::Vector2d(320.0, 240.0));
  EXPECT_TRUE(e.arrows().empty());  // the cell is not valid yet
  probe(e, q, Eigen::Vector2d(0.0, 0.1), trueJ(), Eigen::Vector2d(999.0, 999.0));
  probe(e, q, Eigen::Vector2d(0.1, 0.1), trueJ(), Eigen::Vector2d(999.0, 999.0));
  EXPECT_EQ(e.nodePixels()[4], Eigen::Vector2d(320.0, 240.0));
  const std::vector<jac::JacobianArrow> arrows = e.arrows();
  ASSERT_EQ(arrows.size(), 2u);
  EXPECT_EQ(arrows[0].cell, 4);
  EXPECT_EQ(arrows[0].joint, 0);
  EXPECT_EQ(arrows[1].joint, 1);
  EXPECT_EQ(arrows[0].from_px, Eigen::Vector2d(320.0, 240.0));
  // q1 by 0.0873 rad: (100, -30) * 0.0873 = (8.73, -2.619) px; q2 by 0.1745 rad: (20, 50) * 0.1745 = (3.49, 8.725).
  EXPECT_NEAR(arrows[0].to_px[0], 328.73, 1e-9);
  EXPECT_NEAR(arrows[0].to_px[1], 237.381, 1e-9);
  EXPECT_NEAR(arrows[1].to_px[0], 323.49, 1e-9);
  EXPECT_NEAR(arrows[1].to_px[1], 248.725, 1e-9);
}

TEST_F(JacobianEstimatorFile, SaveWritesTheGridIntoANewFolderAndLoadGivesItBack) {
  jac::JacobianEstimatorConfig c = smallConfig();
  c.model_path = (dir_ / "models" / "jacobian_grid.yaml").string();
  jac::JacobianEstimator e(c);
  fillNode(e, 1, 1);
  ASSERT_TRUE(e.dirty());
  e.save();
  EXPECT_FALSE(e.dirty());
  ASSERT_TRUE(fs::exists(c.model_path));

  jac::JacobianEstimatorConfig other = smallConfig();
  other.online_enabled = true;
  jac::JacobianEstimator loaded(other);
  loaded.load(c.model_path);
  EXPECT_EQ(loaded.grid().spec().n1, 3);
  EXPECT_EQ(loaded.grid().validCellCount(), 1);
  EXPECT_EQ(loaded.grid().cell(1, 1).J, e.grid().cell(1, 1).J);
  EXPECT_EQ(loaded.nodePixels().size(), 9u);
  EXPECT_TRUE(loaded.nodeDq(4).empty());  // samples are not in the file
  ASSERT_NE(loaded.online(), nullptr);  // one valid cell is enough to start from
  EXPECT_FALSE(loaded.dirty());
}

TEST_F(JacobianEstimatorFile, FileThatFailsToLoadIsNeverOverwritten) {
  fs::create_directories(dir_);
  const std::string path = (dir_ / "jacobian_grid.yaml").string();
  { std::ofstream(path) << "format: something_else\n"; }
  const std::string before = readAll(path);
  jac::JacobianEstimatorConfig c = smallConfig();
  c.model_path = path;
  jac::JacobianEstimator e(c);
  EXPECT_THROW(e.load(path), jac::JacobianGridFileError);
  EXPECT_TRUE(e.modelPath().empty());
  EXPECT_EQ(e.grid().validCellCount(), 0);  // learning from scratch
  fillNode(e, 0, 0);
  e.save();
  EXPECT_FALSE(e.dirty());
  EXPECT_EQ(readAll(path), before);
}

TEST_F(JacobianEstimatorFile, AGridForAnotherArmOrGridIsRefusedKeptAndNeverOverwritten) {
  jac::JacobianEstimatorConfig c = smallConfig();
  c.model_path = (dir_ / "jacobian.yml").string();
  jac::JacobianEstimator learnt(c);
  fillNode(learnt, 1, 1);
  learnt.save();
  const std::string before = readAll(c.model_path);

  std::vector<std::pair<std::string, std::function<void(jac::JacobianGridSpec&)>>> others = {
      {"other n1", [](jac::JacobianGridSpec& s) { s.n1 = 4; }},
      {"other n2", [](jac::JacobianGridSpec& s) { s.n2 = 5; }},
      {"other q_min", [](jac::JacobianGridSpec& s) { s.q_min[1] = -0.5; }},
      {"other q_max", [](jac::JacobianGridSpec& s) { s.q_max[0] = 2.5; }}};
  for (const auto& [name, change] : others) {
    SCOPED_TRACE(name);
    jac::JacobianEstimatorConfig other = c;
    change(other.grid);
    jac::JacobianEstimator e(other);
    fillNode(e, 0, 0);  // something learnt already (where the node at q = 0 lies), which a refused file must not replace
    const int valid_before = e.grid().validCellCount();
    try {
      e.load(c.model_path);
      ADD_FAILURE() << "loaded a grid for another arm";
    } catch (const jac::JacobianGridFileError& error) {
      EXPECT_EQ(error.path(), c.model_path);
      EXPECT_NE(std::string(error.what()).find("for another arm or grid: its grid is 3 x 3 over q1 [0, 2]"),
                std::string::npos) << error.what();
    }
    EXPECT_EQ(e.grid().spec().n1, other.grid.n1);
    EXPECT_EQ(e.grid().validCellCount(), valid_before) << "the grid stays as it was";
    EXPECT_TRUE(e.modelPath().empty()) << "saving to the refused file is switched off";
    e.save();
    EXPECT_EQ(readAll(c.model_path), before);
  }
  EXPECT_EQ(jac::specMismatch(c.grid, c.grid), "");
  jac::JacobianGridSpec rounded = c.grid;
  rounded.q_max[1] += 1e-12;  // what a text round trip may cost at most
  EXPECT_EQ(jac::specMismatch(rounded, c.grid), "");
}

TEST_F(JacobianEstimatorFile, LoadingAnotherFileKeepsTheModelPath) {
  jac::JacobianEstimatorConfig c = smallConfig();
  c.model_path = (dir_ / "out.yaml").string();
  jac::JacobianEstimator e(c);
  EXPECT_THROW(e.load((dir_ / "missing.yaml").string()), jac::JacobianGridFileError);
  EXPECT_EQ(e.modelPath(), c.model_path);
}

TEST_F(JacobianEstimatorFile, SaveIntoAnUnwritablePlaceThrowsNamingTheFile) {
  fs::create_directories(dir_);
  { std::ofstream(dir_ / "a_file") << "x"; }
  jac::JacobianEstimatorConfig c = smallConfig();
  c.model_path = (dir_ / "a_file" / "grid.yaml").string();  // a folder under a regular file
  jac::JacobianEstimator e(c);
  EXPECT_THROW(e.save(), std::runtime_error);
}
