#include "visual_collision_learning/collision/collision_feature_memory.h"

#include "../support/config_test_support.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "../support/model_file_test_support.h"

namespace collision = visual_collision_learning::collision;
namespace vision = visual_collision_learning::vision;
namespace support = visual_collision_learning::test_support;
namespace fs = std::filesystem;

namespace {

using support::readAll;
using support::replaceOnce;

/// A feature at (x, y) with descriptor 200 e_k (+ extra at dimension k + 1).
collision::CollisionFeature feature(int k, float x, float y, float extra = 0.0f) {
  collision::CollisionFeature f;
  f.descriptor[static_cast<std::size_t>(k)] = 200.0f;
  f.descriptor[static_cast<std::size_t>(k + 1)] = extra;
  f.keypoint.x = x;
  f.keypoint.y = y;
  f.keypoint.size = 4.0f;
  f.q = Eigen::Vector2d(0.1 * k, 1.0);
  f.dq = Eigen::Vector2d(0.05, 0.0);
  f.body_px = Eigen::Vector2d(x - 5.0, y);
  return f;
}

collision::CollisionMemoryConfig config(double dedup_distance, double dedup_px, int max_entries) {
  collision::CollisionMemoryConfig c;
  c.dedup_distance = dedup_distance;
  c.dedup_px = dedup_px;
  c.max_entries = max_entries;
  return c;
}

std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}
std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}

/// Values a careless printer would not give back: thirds, -0, a subnormal, huge and tiny magnitudes.
collision::CollisionFeatureMemory awkwardMemory() {
  collision::CollisionFeatureMemory memory(config(0.0, 0.0, 100));
  for (int n = 0; n < 5; ++n) {
    collision::CollisionFeature f;
    for (int c = 0; c < vision::kDescriptorSize; ++c) {
      f.descriptor[static_cast<std::size_t>(c)] = static_cast<float>((c * 7 + n * 13) % 97) / 3.0f;
    }
    f.descriptor[0] = n == 1 ? -0.0f : 1e-40f;  // subnormal float
    f.descriptor[1] = 3.4e38f;
    f.keypoint = vision::Keypoint{100.0f / 3.0f + n,        2.0f / 7.0f,  1.6f * n + 0.1f,
                                  n == 2 ? -1.0f : 359.99f, 1e-7f / 3.0f, 0x00ff0201 + n};
    f.q = Eigen::Vector2d(M_PI / 3.0 + n, -0.0);
    f.dq = Eigen::Vector2d(1e-310, 1.0 / 3.0);
    f.body_px = Eigen::Vector2d(1e300 / 7.0, -2.0 / 3.0);
    EXPECT_TRUE(memory.add(f));
  }
  return memory;
}

class CollisionMemoryFile : public support::TemporaryFileTest {
 protected:
  CollisionMemoryFile() : TemporaryFileTest("collision_feature_memory_test", collision::kCollisionFeatureFileName) {}

  /// Writes bytes, checks that load() throws a CollisionMemoryFileError naming the file and containing expected,
  /// and that the file is still byte for byte what was written.
  void expectRefused(const std::string& bytes, const std::string& expected,
                     const collision::CollisionMemoryConfig& c = collision::CollisionMemoryConfig()) {
    support::expectRefusedAndUnchanged<collision::CollisionMemoryFileError>(
        path_, bytes, expected, "collision feature file '" + path_ + "'",
        [&] { collision::CollisionFeatureMemory::load(path_, c); });
  }

  std::string savedAwkward() {
    awkwardMemory().save(path_);
    return readAll(path_);
  }
};

}  // namespace

TEST(CollisionFeatureMemory, StartsEmptyAndAdds) {
  collision::CollisionFeatureMemory memory;
  EXPECT_TRUE(memory.empty());
  EXPECT_EQ(memory.size(), 0u);
  EXPECT_TRUE(memory.add(feature(0, 10, 10)));
  EXPECT_FALSE(memory.empty());
  ASSERT_EQ(memory.size(), 1u);
  EXPECT_EQ(memory.entry(0).descriptor[0], 200.0f);
  EXPECT_EQ(memory.entry(0).keypoint.x, 10.0f);
  EXPECT_EQ(memory.entry(0).body_px.x(), 5.0);
  EXPECT_THROW(memory.entry(1), std::out_of_range);
}

TEST(CollisionFeatureMemory, FromFrameCopiesEverything) {
  vision::FeatureSet frame;
  frame.keypoints = {vision::Keypoint{1, 2, 3, 4, 5, 6}, vision::Keypoint{7, 8, 9, 10, 11, 12}};
  frame.descriptors = cv::Mat::zeros(2, vision::kDescriptorSize, CV_32F);
  frame.descriptors.at<float>(1, 127) = 42.0f;
  const collision::CollisionFeature f =
      collision::CollisionFeature::fromFrame(frame, 1, {0.1, 0.2}, {0.3, 0.4}, {50, 60});
  EXPECT_EQ(f.descriptor[127], 42.0f);
  EXPECT_EQ(f.keypoint.x, 7.0f);
  EXPECT_EQ(f.keypoint.octave, 12);
  EXPECT_EQ(f.q.y(), 0.2);
  EXPECT_EQ(f.dq.x(), 0.3);
  EXPECT_EQ(f.body_px.y(), 60.0);
  EXPECT_THROW(collision::CollisionFeature::fromFrame(frame, 2, {0, 0}, {0, 0}, {0, 0}), std::invalid_argument);
}

TEST(CollisionFeatureMemory, DeDuplicatesInDescriptorAndImageSpace) {
  collision::CollisionFeatureMemory memory(config(100.0, 3.0, 100));
  ASSERT_TRUE(memory.add(feature(0, 10, 10)));
  // Same descriptor, same place: a duplicate.
  EXPECT_FALSE(memory.add(feature(0, 10, 10)));
  // Same descriptor, 3 px away (<= dedup_px): still a duplicate; 3.5 px away: a new entry.
  EXPECT_FALSE(memory.add(feature(0, 13, 10)));
  EXPECT_TRUE(memory.add(feature(0, 13.5f, 10)));
  // Same place, descriptor 99 away: a duplicate; exactly 100 away (not < 100): new.
  EXPECT_FALSE(memory.add(feature(0, 10, 10, 99.0f)));
  EXPECT_TRUE(memory.add(feature(0, 10, 10, 100.0f)));
  // Another descriptor at the same place: new.
  EXPECT_TRUE(memory.add(feature(5, 10, 10)));
  EXPECT_EQ(memory.size(), 4u);
  // dedup_distance = 0 turns de-duplication off.
  collision::CollisionFeatureMemory all(config(0.0, 3.0, 100));
  EXPECT_TRUE(all.add(feature(0, 10, 10)));
  EXPECT_TRUE(all.add(feature(0, 10, 10)));
  EXPECT_EQ(all.size(), 2u);
}

TEST(CollisionFeatureMemory, TheCapDropsTheOldestFirst) {
  collision::CollisionFeatureMemory memory(config(100.0, 3.0, 3));
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(memory.add(feature(k, 10.0f * k, 0)));
  ASSERT_EQ(memory.size(), 3u);
  EXPECT_EQ(memory.droppedByCap(), 2u);
  EXPECT_EQ(memory.entry(0).descriptor[2], 200.0f);  // entries 2, 3, 4 remain, oldest first
  EXPECT_EQ(memory.entry(1).descriptor[3], 200.0f);
  EXPECT_EQ(memory.entry(2).descriptor[4], 200.0f);
  // A dropped entry no longer de-duplicates.
  EXPECT_TRUE(memory.add(feature(0, 0, 0)));
  EXPECT_EQ(memory.entry(2).descriptor[0], 200.0f);
}

TEST(CollisionFeatureMemory, RefusesNonFiniteFeaturesAndTracksRevisions) {
  collision::CollisionFeatureMemory memory;
  const std::uint64_t r0 = memory.revision();
  collision::CollisionFeature bad = feature(0, 1, 1);
  bad.descriptor[7] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(memory.add(bad), std::invalid_argument);
  bad = feature(0, 1, 1);
  bad.q.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(memory.add(bad), std::invalid_argument);
  EXPECT_TRUE(memory.empty());
  EXPECT_EQ(memory.revision(), r0);
  ASSERT_TRUE(memory.add(feature(0, 1, 1)));
  const std::uint64_t r1 = memory.revision();
  EXPECT_NE(r1, r0);
  EXPECT_FALSE(memory.add(feature(0, 1, 1)));  // a duplicate changes nothing
  EXPECT_EQ(memory.revision(), r1);
  // Another memory never shares a revision, so a copy assigned over this one is noticed.
  collision::CollisionFeatureMemory other;
  EXPECT_NE(other.revision(), r1);
  memory = other;
  EXPECT_NE(memory.revision(), r1);
  memory.add(feature(3, 1, 1));
  const std::uint64_t r2 = memory.revision();
  memory.clear();
  EXPECT_TRUE(memory.empty());
  EXPECT_NE(memory.revision(), r2);
}

TEST(CollisionMemoryConfig, ValidationNamesTheField) {
  auto field = [](const collision::CollisionMemoryConfig& c) {
    return visual_collision_learning::testing::rejectedField(c);
  };
  EXPECT_EQ(field(collision::CollisionMemoryConfig()), "(accepted)");
  EXPECT_EQ(field(config(-1.0, 3.0, 10)), "collision.memory.dedup_distance");
  EXPECT_EQ(field(config(100.0, std::numeric_limits<double>::quiet_NaN(), 10)), "collision.memory.dedup_px");
  EXPECT_EQ(field(config(100.0, 3.0, 0)), "collision.memory.max_entries");
  EXPECT_THROW(collision::CollisionFeatureMemory(config(100.0, 3.0, 0)), collision::ConfigError);
}

TEST_F(CollisionMemoryFile, SavingIntoAFolderNotMadeYetMakesIt) {
  // A run that skipped the phases whose learners make results_dir/models (models_dir:=) lost its memory here.
  const std::string nested = (dir_ / "results" / "models" / collision::kCollisionFeatureFileName).string();
  const collision::CollisionFeatureMemory memory = awkwardMemory();
  memory.save(nested);
  EXPECT_EQ(collision::CollisionFeatureMemory::load(nested, config(0.0, 0.0, 100)).size(), memory.size());
}

TEST_F(CollisionMemoryFile, RoundTripsBitExactly) {
  const collision::CollisionFeatureMemory memory = awkwardMemory();
  memory.save(path_);
  ASSERT_EQ(::chmod(path_.c_str(), 0444), 0);  // loading needs no write access
  const collision::CollisionFeatureMemory loaded =
      collision::CollisionFeatureMemory::load(path_, config(0.0, 0.0, 100));
  ASSERT_EQ(loaded.size(), memory.size());
  for (std::size_t n = 0; n < memory.size(); ++n) {
    const collision::CollisionFeature& a = memory.entry(n);
    const collision::CollisionFeature& b = loaded.entry(n);
    for (int c = 0; c < vision::kDescriptorSize; ++c) {
      ASSERT_EQ(bits(a.descriptor[static_cast<std::size_t>(c)]), bits(b.descriptor[static_cast<std::size_t>(c)]))
          << "entry " << n << " dimension " << c;
    }
    EXPECT_EQ(bits(a.keypoint.x), bits(b.keypoint.x));
    EXPECT_EQ(bits(a.keypoint.y), bits(b.keypoint.y));
    EXPECT_EQ(bits(a.keypoint.size), bits(b.keypoint.size));
    EXPECT_EQ(bits(a.keypoint.angle), bits(b.keypoint.angle));
    EXPECT_EQ(bits(a.keypoint.response), bits(b.keypoint.response));
    EXPECT_EQ(a.keypoint.octave, b.keypoint.octave);
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(bits(a.q[k]), bits(b.q[k]));
      EXPECT_EQ(bits(a.dq[k]), bits(b.dq[k]));
      EXPECT_EQ(bits(a.body_px[k]), bits(b.body_px[k]));
    }
  }
  EXPECT_TRUE(std::signbit(loaded.entry(1).descriptor[0]));
  EXPECT_EQ(loaded.entry(0).descriptor[0], 1e-40f);
  EXPECT_TRUE(std::signbit(loaded.entry(0).q.y()));
  EXPECT_NE(loaded.revision(), memory.revision());
  // Saving the loaded memory gives the same bytes.
  const std::string again = (dir_ / "again.yml").string();
  loaded.save(again);
  EXPECT_EQ(readAll(again), readAll(path_));
}

TEST_F(CollisionMemoryFile, WritesTheDocumentedLayoutAndNoTemporaryFile) {
  collision::CollisionFeatureMemory memory(config(100.0, 3.0, 10));
  collision::CollisionFeature f = feature(0, 101.5f, 80.25f);
  f.keypoint.angle = 12.5f;
  f.keypoint.octave = 2;
  ASSERT_TRUE(memory.add(f));
  memory.save(path_);
  const std::string text = readAll(path_);
  EXPECT_EQ(text.rfind("# visual_collision_learning collision-relevant features", 0), 0u) << text.substr(0, 100);
  EXPECT_NE(text.find("\nformat: vcl_collision_features\nversion: 1\ndescriptor_size: 128\ncount: 1\nentries:\n"
                      "  - {x: 101.5, y: 80.25, size: 4, angle: 12.5, response: 0, octave: 2, q: [0, 1], "
                      "dq: [0.050000000000000003, 0], body: [96.5, 80.25], d: [200, 0, 0, "),
            std::string::npos)
      << text.substr(0, 400);
  const std::size_t sum = text.rfind("checksum_fnv1a64: ");
  ASSERT_NE(sum, std::string::npos);
  EXPECT_EQ(text.size(), sum + 18 + 16 + 1);  // 16 hex digits and the final newline
  // An empty memory has a valid file too.
  collision::CollisionFeatureMemory().save(path_);
  EXPECT_TRUE(collision::CollisionFeatureMemory::load(path_).empty());
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), collision::kCollisionFeatureFileName);
  }
  EXPECT_EQ(files, 1);
}

TEST_F(CollisionMemoryFile, SavingWhereNoFolderCanBeMadeThrowsNamingThePath) {
  std::ofstream(dir_ / "a_file") << "x";  // a file where the folder would have to be
  const std::string bad = (dir_ / "a_file" / "models" / "features.yml").string();
  try {
    awkwardMemory().save(bad);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST_F(CollisionMemoryFile, AMissingFileIsRefused) {
  try {
    collision::CollisionFeatureMemory::load(path_);
    ADD_FAILURE() << "no error";
  } catch (const collision::CollisionMemoryFileError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path_));
}

TEST_F(CollisionMemoryFile, TruncatedFilesAreRefused) {
  const std::string good = savedAwkward();
  const std::size_t entries = good.find("entries:\n") + 9;
  const std::size_t third = good.find("\n  - ", good.find("\n  - ", entries) + 1) + 1;
  const std::size_t checksum = good.rfind("checksum_fnv1a64");
  // In the header, in the middle of an entry line, just after an entry line, without the checksum line, without
  // the final newline.
  for (const std::size_t length : {std::size_t{40}, entries + 300, third, good.size() / 2, checksum, good.size() - 1}) {
    SCOPED_TRACE("truncated to " + std::to_string(length) + " of " + std::to_string(good.size()) + " bytes");
    expectRefused(good.substr(0, length), "truncated");
  }
  expectRefused("", "empty file");
}

TEST_F(CollisionMemoryFile, AnotherFormatOrVersionIsRefused) {
  const std::string good = savedAwkward();
  expectRefused(replaceOnce(good, "\nversion: 1\n", "\nversion: 2\n"),
                "unsupported format version 2 (this build reads version 1)");
  expectRefused(replaceOnce(good, "format: vcl_collision_features", "format: vcl_jacobian_grid"),
                "wrong format 'vcl_jacobian_grid', expected 'vcl_collision_features'");
  expectRefused(replaceOnce(good, "descriptor_size: 128", "descriptor_size: 64"), "descriptor size 64, expected 128");
  expectRefused("n1: 11\nn2: 11\n", "not a collision feature file");
}

TEST_F(CollisionMemoryFile, AWrongCountIsRefused) {
  const std::string good = savedAwkward();
  expectRefused(replaceOnce(good, "count: 5", "count: 6"), "wrong count: 5 entry lines, count is 6");
  expectRefused(replaceOnce(good, "count: 5", "count: 4"), "wrong count: more entry lines than count = 4");
  // An entry line removed (the count left at 5).
  const std::size_t last = good.rfind("\n  - ") + 1;
  const std::size_t end = good.find('\n', last) + 1;
  expectRefused(good.substr(0, last) + good.substr(end), "wrong count: 4 entry lines, count is 5");
  // The same count, but more entries than the configuration allows.
  expectRefused(good, "holds 5 entries, more than collision.memory.max_entries = 4", config(100.0, 3.0, 4));
}

TEST_F(CollisionMemoryFile, NonFiniteAndMalformedValuesAreRefused) {
  const std::string good = savedAwkward();
  // The first entry's descriptor starts with the subnormal 1e-40f, printed %.9g.
  const std::string first = "d: [9.9999461e-41, ";
  ASSERT_NE(good.find(first), std::string::npos) << good.substr(good.find("d: ["), 40);
  expectRefused(replaceOnce(good, first, "d: [nan, "), "non-finite value 'nan'");
  expectRefused(replaceOnce(good, first, "d: [inf, "), "non-finite value 'inf'");
  expectRefused(replaceOnce(good, first, "d: [1e99, "), "'1e99' is not a number");  // out of float range
  expectRefused(replaceOnce(good, first, "d: [.nan, "), "'.nan' is not a number");
  expectRefused(replaceOnce(good, "octave: 16712193,", "octave: 1.5,"), "'1.5' is not a number");
  expectRefused(replaceOnce(good, ", body: [", ", bod: ["), "line 7, column 197: expected ', body: '");
  // A descriptor one value short.
  const std::size_t line_end = good.find("]}\n");
  const std::size_t last_comma = good.rfind(", ", line_end);
  expectRefused(good.substr(0, last_comma) + good.substr(line_end), "expected ', '");
  expectRefused(good + "extra\n", "trailing data after the checksum line");
}

TEST_F(CollisionMemoryFile, AnEditedValueOrChecksumFailsTheChecksum) {
  const std::string good = savedAwkward();
  expectRefused(replaceOnce(good, "octave: 16712193,", "octave: 16712194,"), "checksum mismatch");
  expectRefused(replaceOnce(good, "q: [1.0471975511965976, -0]", "q: [1.0471975511965977, -0]"), "checksum mismatch");
  std::string bad_sum = good;
  const std::size_t at = good.rfind("checksum_fnv1a64: ") + 18;
  bad_sum[at] = bad_sum[at] == '0' ? '1' : '0';
  expectRefused(bad_sum, "checksum mismatch");
  expectRefused(replaceOnce(good, "checksum_fnv1a64: ", "checksum_fnv1a64: 0"),
                "is not 'checksum_fnv1a64: <16 hex digits>'");
}
