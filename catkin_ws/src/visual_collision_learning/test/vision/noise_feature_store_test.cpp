#include "visual_collision_learning/vision/noise_feature_store.h"

#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace vision = visual_collision_learning::vision;

namespace {

std::vector<float> oneHot(int dimension, float value) {
  std::vector<float> d(vision::kDescriptorSize, 0.0f);
  d[dimension] = value;
  return d;
}

cv::Mat row(const std::vector<float>& d) { return cv::Mat(d, true).reshape(1, 1); }

/// Features k = 0..n-1 at (k, 2k) with descriptor 10 * e_k (k < 128).
vision::FeatureSet features(int n) {
  vision::FeatureSet set;
  set.descriptors = cv::Mat::zeros(n, vision::kDescriptorSize, CV_32F);
  for (int k = 0; k < n; ++k) {
    vision::Keypoint p;
    p.x = static_cast<float>(k);
    p.y = 2.0f * k;
    p.size = 1.5f + k;
    p.angle = 10.0f * k;
    p.response = 0.01f * k;
    p.octave = 256 * k + 1;
    set.keypoints.push_back(p);
    set.descriptors.at<float>(k, k % vision::kDescriptorSize) = 10.0f;
    set.descriptors.at<float>(k, 127) = 0.125f * k;
  }
  return set;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::vector<std::string> listDirectory(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name != "." && name != "..") names.push_back(name);
    }
    closedir(d);
  }
  return names;
}

class NoiseFeatureStoreFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = ::testing::TempDir() + "noise_store_XXXXXX";
    ASSERT_NE(mkdtemp(&pattern[0]), nullptr);
    dir_ = pattern;
    path_ = dir_ + "/noise.bin";
  }
  void TearDown() override {
    for (const std::string& name : listDirectory(dir_)) std::remove((dir_ + "/" + name).c_str());
    rmdir(dir_.c_str());
  }

  /// Expects load() to throw a NoiseStoreFileError naming the file and containing `words`, and the file
  /// to be left byte-identical.
  void expectRefused(const std::string& words) {
    const std::string before = readBytes(path_);
    try {
      vision::NoiseFeatureStore::load(path_);
      ADD_FAILURE() << "no exception, expected '" << words << "'";
    } catch (const vision::NoiseStoreFileError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path_), std::string::npos) << what;
      EXPECT_NE(what.find(words), std::string::npos) << what;
      EXPECT_EQ(e.path(), path_);
    }
    EXPECT_EQ(readBytes(path_), before) << "load must not modify the file";
  }

  std::string dir_, path_;
};

}  // namespace

TEST(NoiseFeatureStore, AddKeepsTheChosenFeatures) {
  vision::NoiseFeatureStore store;
  EXPECT_TRUE(store.empty());
  store.add(features(5), {1, 3});
  ASSERT_EQ(store.size(), 2u);
  EXPECT_EQ(store.keypoints()[0].x, 1.0f);
  EXPECT_EQ(store.keypoints()[1].y, 6.0f);
  EXPECT_EQ(store.descriptors().rows, 2);
  EXPECT_EQ(store.descriptors().at<float>(1, 3), 10.0f);
  store.add(features(2), {0});
  EXPECT_EQ(store.size(), 3u);
  store.clear();
  EXPECT_TRUE(store.empty());
  EXPECT_EQ(store.descriptors().cols, vision::kDescriptorSize);
}

TEST(NoiseFeatureStore, AddRejectsBadIndicesAndSetsAddingNothing) {
  vision::NoiseFeatureStore store;
  store.add(features(3), {0});
  EXPECT_THROW(store.add(features(3), {1, 3}), std::invalid_argument);
  EXPECT_THROW(store.add(features(3), {-1}), std::invalid_argument);
  vision::FeatureSet bad = features(3);
  bad.descriptors = cv::Mat::zeros(3, 64, CV_32F);
  EXPECT_THROW(store.add(bad, {0}), std::invalid_argument);
  EXPECT_EQ(store.size(), 1u);
}

TEST(NoiseFeatureStore, NearestDistanceAndIsNoiseHandWorked) {
  vision::FeatureSet set;
  set.descriptors = cv::Mat::zeros(2, vision::kDescriptorSize, CV_32F);
  set.keypoints.resize(2);
  set.descriptors.at<float>(0, 0) = 10.0f;
  set.descriptors.at<float>(1, 1) = 10.0f;
  vision::NoiseFeatureStore store;
  EXPECT_EQ(store.nearestDistance(row(oneHot(0, 10.0f))), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(store.isNoise(row(oneHot(0, 10.0f)), 100.0));
  store.add(set, {0, 1});
  // 10 e_0 + 1 e_2 is at distance 1 from the first, sqrt(201) from the second.
  std::vector<float> q = oneHot(0, 10.0f);
  q[2] = 1.0f;
  EXPECT_FLOAT_EQ(static_cast<float>(store.nearestDistance(row(q))), 1.0f);
  EXPECT_TRUE(store.isNoise(row(q), 1.5));
  EXPECT_FALSE(store.isNoise(row(q), 1.0)) << "strictly closer than the threshold";
  EXPECT_FLOAT_EQ(static_cast<float>(store.nearestDistance(row(oneHot(5, 10.0f)))), std::sqrt(200.0f));
  EXPECT_THROW(store.nearestDistance(cv::Mat::zeros(1, 64, CV_32F)), std::invalid_argument);
  EXPECT_THROW(store.isNoise(cv::Mat::zeros(1, 128, CV_64F), 1.0), std::invalid_argument);
}

TEST_F(NoiseFeatureStoreFile, SaveLoadRoundTripIsExact) {
  vision::NoiseFeatureStore store;
  store.add(features(40), {0, 5, 7, 39});
  store.save(path_);
  const vision::NoiseFeatureStore loaded = vision::NoiseFeatureStore::load(path_);
  ASSERT_EQ(loaded.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const vision::Keypoint& a = store.keypoints()[i];
    const vision::Keypoint& b = loaded.keypoints()[i];
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.size, b.size);
    EXPECT_EQ(a.angle, b.angle);
    EXPECT_EQ(a.response, b.response);
    EXPECT_EQ(a.octave, b.octave);
  }
  EXPECT_EQ(cv::norm(store.descriptors(), loaded.descriptors(), cv::NORM_INF), 0.0);
  EXPECT_EQ(readBytes(path_).size(), 24u + 4u * (24u + 512u) + 8u) << "header, 4 records, checksum";

  const std::string first = readBytes(path_);
  loaded.save(path_);
  EXPECT_EQ(readBytes(path_), first) << "save(load(f)) == f";
  EXPECT_EQ(listDirectory(dir_), std::vector<std::string>{"noise.bin"}) << "no temporary file left behind";
}

TEST_F(NoiseFeatureStoreFile, EmptyStoreRoundTrips) {
  vision::NoiseFeatureStore().save(path_);
  EXPECT_TRUE(vision::NoiseFeatureStore::load(path_).empty());
}

TEST_F(NoiseFeatureStoreFile, SaveReplacesAnExistingFile) {
  vision::NoiseFeatureStore big;
  big.add(features(10), {0, 1, 2, 3, 4, 5});
  big.save(path_);
  vision::NoiseFeatureStore small;
  small.add(features(10), {9});
  small.save(path_);
  const vision::NoiseFeatureStore loaded = vision::NoiseFeatureStore::load(path_);
  ASSERT_EQ(loaded.size(), 1u);
  EXPECT_EQ(loaded.keypoints()[0].x, 9.0f);
}

TEST_F(NoiseFeatureStoreFile, SaveIntoAMissingDirectoryThrowsNamingTheFile) {
  const std::string path = dir_ + "/no/such/dir/noise.bin";
  try {
    vision::NoiseFeatureStore().save(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(NoiseFeatureStoreFile, MissingFileIsRefusedNamingIt) {
  try {
    vision::NoiseFeatureStore::load(path_);
    FAIL() << "no exception";
  } catch (const vision::NoiseStoreFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST_F(NoiseFeatureStoreFile, TruncatedFilesAreRefusedAndLeftAlone) {
  vision::NoiseFeatureStore store;
  store.add(features(8), {0, 1, 2, 3, 4, 5, 6, 7});
  store.save(path_);
  const std::string whole = readBytes(path_);
  for (const std::size_t length : {std::size_t{0}, std::size_t{10}, std::size_t{31}}) {
    writeBytes(path_, whole.substr(0, length));
    expectRefused("truncated");
  }
  for (const std::size_t cut : {std::size_t{1}, std::size_t{8}, std::size_t{9}, std::size_t{536}, std::size_t{1000}}) {
    writeBytes(path_, whole.substr(0, whole.size() - cut));
    expectRefused("truncated");
  }
  writeBytes(path_, whole + "x");
  expectRefused("padded");
}

TEST_F(NoiseFeatureStoreFile, GarbageAndEditedFilesAreRefusedAndLeftAlone) {
  vision::NoiseFeatureStore store;
  store.add(features(8), {0, 1, 2, 3});
  store.save(path_);
  const std::string whole = readBytes(path_);

  cv::RNG rng(5);
  std::string garbage(whole.size(), '\0');
  for (char& c : garbage) c = static_cast<char>(rng.uniform(0, 256));
  writeBytes(path_, garbage);
  expectRefused("not a noise feature store");

  writeBytes(path_, "features:\n  - [1, 2, 3]\n" + std::string(200, ' '));
  expectRefused("not a noise feature store");

  std::string edited = whole;
  edited[24 + 536 + 30] ^= 0x01;  // one bit of the second record's descriptor
  writeBytes(path_, edited);
  expectRefused("checksum mismatch");

  edited = whole;
  edited[whole.size() - 1] ^= 0x40;  // the checksum itself
  writeBytes(path_, edited);
  expectRefused("checksum mismatch");

  edited = whole;
  edited[8] = 3;  // version
  writeBytes(path_, edited);
  expectRefused("unsupported format version 3");

  edited = whole;
  edited[12] = 64;  // descriptor size
  writeBytes(path_, edited);
  expectRefused("descriptor size 64");

  edited = whole;
  edited[16] = 5;  // count: 5 records announced, 4 present
  writeBytes(path_, edited);
  expectRefused("announces 5 features");

  edited = whole;
  edited[23] = 0x7f;  // a huge count
  writeBytes(path_, edited);
  expectRefused("more than the file holds");
}

namespace {

/// n keypoints at (x0 + k * step, 50), descriptor k one-hot on dimension k % 128 (scaled to 200).
vision::FeatureSet makeRow(int n, float x0, float step, int dim_offset = 0) {
  vision::FeatureSet f;
  f.descriptors = cv::Mat::zeros(n, 128, CV_32F);
  for (int k = 0; k < n; ++k) {
    vision::Keypoint kp;
    kp.x = x0 + k * step;
    kp.y = 50.0f;
    kp.size = 4.0f;
    f.keypoints.push_back(kp);
    f.descriptors.at<float>(k, (k + dim_offset) % 128) = 200.0f;
  }
  return f;
}

std::vector<int> all(int n) {
  std::vector<int> v(n);
  for (int k = 0; k < n; ++k) v[k] = k;
  return v;
}

}  // namespace

TEST(NoiseFeatureStoreLimits, TheSameFeatureAtTheSamePlaceIsKeptOnce) {
  vision::NoiseStoreLimits limits;
  limits.dedup_px = 2.0;
  limits.dedup_distance = 50.0;
  vision::NoiseFeatureStore store(limits);
  const auto row = makeRow(10, 10.0f, 20.0f);
  store.add(row, all(10));
  store.add(row, all(10));  // seen again: all duplicates
  EXPECT_EQ(store.size(), 10u);
  EXPECT_EQ(store.offered(), 20u);
  EXPECT_EQ(store.duplicates(), 10u);
  // The same descriptors 5 px away, or other descriptors at the same places, are new.
  store.add(makeRow(10, 15.0f, 20.0f), all(10));
  store.add(makeRow(10, 10.0f, 20.0f, 1), all(10));
  EXPECT_EQ(store.size(), 30u);
}

TEST(NoiseFeatureStoreLimits, TheCapKeepsASeededUniformSample) {
  vision::NoiseStoreLimits limits;
  limits.max_entries = 100;
  vision::NoiseFeatureStore a(limits), b(limits);
  for (int r = 0; r < 10; ++r) {
    a.add(makeRow(100, 0.0f, 1.0f, r), all(100));
    b.add(makeRow(100, 0.0f, 1.0f, r), all(100));
  }
  ASSERT_EQ(a.size(), 100u);
  EXPECT_EQ(a.offered(), 1000u);
  // Same seed, same entries; and the sample is spread over all ten rows offered, not the first or the last.
  int later_half = 0;
  for (std::size_t e = 0; e < a.size(); ++e) {
    const int row = static_cast<int>(e);
    EXPECT_EQ(cv::norm(a.descriptors().row(row), b.descriptors().row(row)), 0.0);
    EXPECT_EQ(a.keypoints()[e].x, b.keypoints()[e].x);
    cv::Point hot;
    cv::minMaxLoc(a.descriptors().row(row), nullptr, nullptr, nullptr, &hot);
    const int r = (hot.x - static_cast<int>(a.keypoints()[e].x) + 128) % 128;  // the row it was offered in
    later_half += r >= 5;
  }
  EXPECT_GT(later_half, 25);  // a uniform sample puts ~50 of the 100 in rows 5..9
  EXPECT_LT(later_half, 75);
}
