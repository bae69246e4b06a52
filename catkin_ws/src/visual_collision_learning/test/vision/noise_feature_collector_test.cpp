#include "visual_collision_learning/vision/noise_feature_collector.h"

#include "visual_collision_learning/vision/config_error.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace vision = visual_collision_learning::vision;
namespace fs = std::filesystem;

namespace {

/// n keypoints at (k, 2k) px with descriptor row k filled with k.
vision::FeatureSet frame(int n) {
  vision::FeatureSet set;
  set.descriptors = cv::Mat(n, vision::kDescriptorSize, CV_32F);
  for (int k = 0; k < n; ++k) {
    vision::Keypoint p;
    p.x = static_cast<float>(k);
    p.y = static_cast<float>(2 * k);
    set.keypoints.push_back(p);
    set.descriptors.row(k).setTo(static_cast<float>(k));
  }
  return set;
}

vision::BodyResult found(std::vector<int> unmatched) {
  vision::BodyResult body;
  body.found = true;
  body.unmatched_after_indices = std::move(unmatched);
  body.unmatched_count = static_cast<int>(body.unmatched_after_indices.size());
  return body;
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class NoiseFeatureCollectorFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vcl_noise_collector_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  vision::NoiseFeatureCollectorConfig configAt(const fs::path& path, int save_every = 20) const {
    vision::NoiseFeatureCollectorConfig c;
    c.path = path.string();
    c.save_every = save_every;
    return c;
  }
  fs::path dir_;
};

}  // namespace

TEST(NoiseFeatureCollector, NegativeSaveEveryAndBadLimitsAreRefused) {
  vision::NoiseFeatureCollectorConfig c;
  c.save_every = -1;
  try {
    vision::NoiseFeatureCollector collector(c);
    FAIL() << "no exception";
  } catch (const vision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "save_every");
  }
  c.save_every = 0;  // only when the caller saves
  EXPECT_NO_THROW(vision::NoiseFeatureCollector{c});
  c.limits.dedup_px = -1;
  try {
    vision::NoiseFeatureCollector collector(c);
    FAIL() << "no exception";
  } catch (const vision::ConfigError& e) {
    EXPECT_EQ(e.parameter(), "noise_store.dedup_px");
  }
}

TEST(NoiseFeatureCollector, WithSaveEveryZeroNoSaveFallsDue) {
  vision::NoiseFeatureCollectorConfig c;
  c.save_every = 0;
  vision::NoiseFeatureCollector collector(c);
  for (int k = 0; k < 50; ++k) EXPECT_FALSE(collector.add(frame(4), found({0, 1})));
}

TEST(NoiseFeatureCollector, KeepsTheUnmatchedKeypointsOfFoundBodiesOnly) {
  vision::NoiseFeatureCollector collector(vision::NoiseFeatureCollectorConfig{});
  vision::BodyResult lost = found({0, 1});
  lost.found = false;
  EXPECT_FALSE(collector.add(frame(5), lost));
  EXPECT_TRUE(collector.store().empty());
  EXPECT_EQ(collector.bodiesFound(), 0);
  EXPECT_FALSE(collector.add(frame(5), found({1, 3})));
  ASSERT_EQ(collector.store().size(), 2u);
  EXPECT_EQ(collector.store().keypoints()[0].x, 1.0f);
  EXPECT_EQ(collector.store().keypoints()[1].y, 6.0f);
  EXPECT_EQ(collector.store().descriptors().at<float>(1, 0), 3.0f);
  EXPECT_EQ(collector.bodiesFound(), 1);
  // A body with every keypoint matched still counts towards the next save.
  EXPECT_FALSE(collector.add(frame(5), found({})));
  EXPECT_EQ(collector.store().size(), 2u);
  EXPECT_EQ(collector.bodiesFound(), 2);
  EXPECT_FALSE(collector.saveEnabled());  // no path
}

TEST(NoiseFeatureCollector, BadIndexAddsNothingAndIsNotCounted) {
  vision::NoiseFeatureCollector collector(vision::NoiseFeatureCollectorConfig{});
  EXPECT_THROW(collector.add(frame(3), found({0, 3})), std::invalid_argument);
  EXPECT_TRUE(collector.store().empty());
  EXPECT_EQ(collector.bodiesFound(), 0);
}

TEST(NoiseFeatureCollector, ASaveFallsDueEverySaveEveryBodies) {
  vision::NoiseFeatureCollectorConfig c;
  c.save_every = 3;
  vision::NoiseFeatureCollector collector(c);
  std::vector<bool> due;
  for (int k = 0; k < 7; ++k) due.push_back(collector.add(frame(2), found({0})));
  EXPECT_EQ(due, (std::vector<bool>{false, false, true, false, false, true, false}));
}

TEST_F(NoiseFeatureCollectorFile, SaveCreatesTheFolderAndLoadGivesTheStoreBack) {
  const fs::path path = dir_ / "models" / "noise_features.bin";
  vision::NoiseFeatureCollector collector(configAt(path));
  collector.save();  // an empty store is not written
  EXPECT_FALSE(fs::exists(path));
  collector.add(frame(4), found({2, 3}));
  collector.save();
  ASSERT_TRUE(fs::exists(path));

  vision::NoiseFeatureCollector loaded(configAt(dir_ / "other.bin"));
  loaded.load(path.string());
  ASSERT_EQ(loaded.store().size(), 2u);
  EXPECT_EQ(loaded.store().keypoints()[1].x, 3.0f);
  EXPECT_EQ(loaded.store().descriptors().at<float>(0, 127), 2.0f);
  EXPECT_TRUE(loaded.saveEnabled());
}

TEST_F(NoiseFeatureCollectorFile, FileThatFailsToLoadIsNeverOverwritten) {
  fs::create_directories(dir_);
  const fs::path path = dir_ / "noise_features.bin";
  { std::ofstream(path) << "not a noise store"; }
  const std::string before = readAll(path);
  vision::NoiseFeatureCollector collector(configAt(path, 1));
  EXPECT_THROW(collector.load(path.string()), vision::NoiseStoreFileError);
  EXPECT_TRUE(collector.store().empty());
  EXPECT_FALSE(collector.saveEnabled());
  EXPECT_TRUE(collector.add(frame(2), found({0})));  // due, but switched off
  collector.save();
  EXPECT_EQ(readAll(path), before);
}

TEST_F(NoiseFeatureCollectorFile, AnotherFileFailingToLoadKeepsSavingOn) {
  vision::NoiseFeatureCollector collector(configAt(dir_ / "noise_features.bin"));
  EXPECT_THROW(collector.load((dir_ / "missing.bin").string()), vision::NoiseStoreFileError);
  EXPECT_TRUE(collector.saveEnabled());
}

TEST_F(NoiseFeatureCollectorFile, SaveIntoAnUnwritablePlaceThrows) {
  fs::create_directories(dir_);
  { std::ofstream(dir_ / "a_file") << "x"; }
  vision::NoiseFeatureCollector collector(configAt(dir_ / "a_file" / "noise.bin"));
  collector.add(frame(2), found({1}));
  EXPECT_THROW(collector.save(), std::runtime_error);
}
