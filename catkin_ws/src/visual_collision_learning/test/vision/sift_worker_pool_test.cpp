#include "visual_collision_learning/vision/sift_worker_pool.h"

#include "visual_collision_learning/vision/config_error.h"
#include "../support/synthetic_texture.h"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace vision = visual_collision_learning::vision;
using visual_collision_learning::test_support::syntheticTexture;

namespace {

/// What the callback saw, in the order it saw it.
struct Delivered {
  std::uint64_t sequence;
  int index;  // the job's payload
  std::string error;
  vision::FeatureSet features;
};

/// Collects results from the pool's callback; thread-safe.
class Collector {
 public:
  vision::SiftWorkerPool::ResultCallback callback() {
    return [this](vision::SiftResult&& r) {
      std::lock_guard<std::mutex> lock(mutex_);
      delivered_.push_back(Delivered{r.sequence, std::any_cast<int>(r.payload), r.error, std::move(r.features)});
    };
  }
  std::vector<Delivered> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::move(delivered_);
  }

 private:
  std::mutex mutex_;
  std::vector<Delivered> delivered_;
};

/// A gate a callback waits at until the test opens it.
class Gate {
 public:
  void open() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      open_ = true;
    }
    cv_.notify_all();
  }
  void pass() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return open_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool open_ = false;
};

void expectSameFeatures(const vision::FeatureSet& a, const vision::FeatureSet& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.keypoints[i].x, b.keypoints[i].x) << what << " keypoint " << i;
    ASSERT_EQ(a.keypoints[i].y, b.keypoints[i].y) << what << " keypoint " << i;
  }
  if (a.size() > 0) {
    EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0) << what;
  }
}

std::string configErrorParameter(const vision::SiftWorkerPoolConfig& config) {
  try {
    config.validate();
  } catch (const vision::ConfigError& e) {
    return e.parameter();
  }
  return "";
}

}  // namespace

TEST(SiftWorkerPool, ConfigOutOfRangeNamesTheParameter) {
  vision::SiftWorkerPoolConfig c;
  EXPECT_EQ(configErrorParameter(c), "");
  c.workers = -1;
  EXPECT_EQ(configErrorParameter(c), "sift_pool.workers");
  c.workers = 65;
  EXPECT_EQ(configErrorParameter(c), "sift_pool.workers");
  c = vision::SiftWorkerPoolConfig();
  c.max_pending = -1;
  EXPECT_EQ(configErrorParameter(c), "sift_pool.max_pending");
  c = vision::SiftWorkerPoolConfig();
  c.sift.image_scale = 0.0;
  EXPECT_EQ(configErrorParameter(c), "sift.image_scale");
  EXPECT_THROW(vision::SiftWorkerPool(c, [](vision::SiftResult&&) {}), vision::ConfigError) << "the pool validates";
  EXPECT_THROW(vision::SiftWorkerPool(vision::SiftWorkerPoolConfig(), nullptr), std::invalid_argument);
}

TEST(SiftWorkerPool, ZeroWorkersMeansTheMachinesCoresAndZeroMaxPendingTwiceThatPlusTwo) {
  vision::SiftWorkerPoolConfig c;
  c.workers = 0;
  const vision::SiftWorkerPool pool(c, [](vision::SiftResult&&) {});
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(pool.workers(), cores);
  EXPECT_EQ(pool.maxPending(), 2 * cores + 2);
  c.workers = 3;
  c.max_pending = 5;
  const vision::SiftWorkerPool three(c, [](vision::SiftResult&&) {});
  EXPECT_EQ(three.workers(), 3);
  EXPECT_EQ(three.maxPending(), 5);
}

TEST(SiftWorkerPool, OneWorkerGivesWhatAnExtractorGivesInOrder) {
  vision::SiftWorkerPoolConfig c;
  c.workers = 1;
  c.sift.image_scale = 0.5;  // the SIFT parameters reach the workers
  c.sift.contrast_threshold = 0.03;
  std::vector<cv::Mat> images;
  for (int i = 0; i < 4; ++i) images.push_back(syntheticTexture(cv::Size(160 + 40 * i, 120), 100 + i));
  Collector collector;
  {
    vision::SiftWorkerPool pool(c, collector.callback());
    EXPECT_EQ(pool.workers(), 1);
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(pool.submit(vision::SiftJob{images[i], i}));
    pool.waitIdle();
  }
  const std::vector<Delivered> got = collector.take();
  ASSERT_EQ(got.size(), 4u);
  vision::SiftExtractor reference(c.sift);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(got[i].sequence, static_cast<std::uint64_t>(i));
    EXPECT_EQ(got[i].index, i);
    EXPECT_EQ(got[i].error, "");
    EXPECT_GT(got[i].features.size(), 10u);
    expectSameFeatures(got[i].features, reference.extract(images[i]), "image " + std::to_string(i));
  }
}

TEST(SiftWorkerPool, KeepsSubmissionOrderWhenLaterFramesFinishFirst) {
  // Big frames alternate with tiny ones, so with several workers a tiny frame submitted after a big one is mostly
  // done first; whichever finishes first, the callback must see 0, 1, 2, ... with each frame's own features.
  const std::vector<cv::Mat> images{syntheticTexture(cv::Size(640, 480), 1), syntheticTexture(cv::Size(64, 48), 2),
                                    syntheticTexture(cv::Size(96, 64), 3), syntheticTexture(cv::Size(48, 48), 4)};
  vision::SiftExtractor reference;
  std::vector<vision::FeatureSet> expected;
  for (const cv::Mat& image : images) expected.push_back(reference.extract(image));
  vision::SiftWorkerPoolConfig c;
  c.workers = 3;
  c.max_pending = 8;
  constexpr int kJobs = 24;
  Collector collector;
  {
    vision::SiftWorkerPool pool(c, collector.callback());
    for (int i = 0; i < kJobs; ++i) ASSERT_TRUE(pool.submit(vision::SiftJob{images[i % 4], i}));
    pool.waitIdle();
  }
  const std::vector<Delivered> got = collector.take();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kJobs));
  for (int i = 0; i < kJobs; ++i) {
    EXPECT_EQ(got[i].sequence, static_cast<std::uint64_t>(i));
    EXPECT_EQ(got[i].index, i);
    EXPECT_EQ(got[i].error, "");
    expectSameFeatures(got[i].features, expected[i % 4], "job " + std::to_string(i));
  }
}

TEST(SiftWorkerPool, ErrorsAreDeliveredInTheirPlace) {
  const cv::Mat image = syntheticTexture(cv::Size(200, 150), 9);
  vision::SiftWorkerPoolConfig c;
  c.workers = 2;
  constexpr int kJobs = 12;
  std::vector<vision::SiftResult> results;
  std::mutex mutex;
  {
    vision::SiftWorkerPool pool(c, [&](vision::SiftResult&& r) {
      std::lock_guard<std::mutex> lock(mutex);
      results.push_back(std::move(r));
    });
    for (int i = 0; i < kJobs; ++i) {
      const cv::Mat job_image = i % 3 == 1 ? cv::Mat() : image;  // every third frame is empty
      ASSERT_TRUE(pool.submit(vision::SiftJob{job_image, i}));
    }
    pool.waitIdle();
  }
  ASSERT_EQ(results.size(), static_cast<std::size_t>(kJobs));
  for (int i = 0; i < kJobs; ++i) {
    const vision::SiftResult& r = results[i];
    EXPECT_EQ(r.sequence, static_cast<std::uint64_t>(i));
    EXPECT_EQ(std::any_cast<int>(r.payload), i);
    if (i % 3 == 1) {
      EXPECT_FALSE(r.ok());
      EXPECT_NE(r.error.find("empty"), std::string::npos) << r.error;
      EXPECT_TRUE(r.features.empty());
    } else {
      EXPECT_TRUE(r.ok()) << r.error;
      EXPECT_GT(r.features.size(), 10u);
      EXPECT_EQ(r.image.data, image.data) << "the job's image header comes back";
      EXPECT_GT(r.total_ms, 0.0);
      EXPECT_GT(r.sift_ms, 0.0);
      EXPECT_GE(r.total_ms, r.sift_ms);
    }
  }
}

TEST(SiftWorkerPool, NeverHoldsMoreThanMaxPendingAndResumesAsResultsGo) {
  // Frame k is delivered only when no more than k + max_pending frames have been submitted: submit() waits for room.
  // The first frame is big, so the submitter reaches the bound long before it is delivered.
  const cv::Mat big = syntheticTexture(cv::Size(640, 480), 5);
  const cv::Mat small = syntheticTexture(cv::Size(64, 64), 6);
  vision::SiftWorkerPoolConfig c;
  c.workers = 2;
  c.max_pending = 3;
  constexpr int kJobs = 15;
  std::atomic<int> submitted{0};
  std::vector<int> submitted_at_delivery;
  {
    vision::SiftWorkerPool pool(c, [&](vision::SiftResult&& r) {
      EXPECT_EQ(std::any_cast<int>(r.payload), static_cast<int>(submitted_at_delivery.size()));
      submitted_at_delivery.push_back(submitted.load());  // one call at a time: no lock needed
    });
    for (int i = 0; i < kJobs; ++i) {
      ASSERT_TRUE(pool.submit(vision::SiftJob{i % 5 == 0 ? big : small, i}));
      ++submitted;
    }
    pool.waitIdle();
  }
  ASSERT_EQ(submitted_at_delivery.size(), static_cast<std::size_t>(kJobs));
  for (int k = 0; k < kJobs; ++k) {
    EXPECT_LE(submitted_at_delivery[k], k + c.max_pending) << "frame " << k;
  }
}

TEST(SiftWorkerPool, StopWakesASubmitWaitingForRoom) {
  const cv::Mat image = syntheticTexture(cv::Size(64, 64), 8);
  vision::SiftWorkerPoolConfig c;
  c.workers = 1;
  c.max_pending = 2;
  Gate gate;
  std::atomic<int> calls{0};
  vision::SiftWorkerPool pool(c, [&](vision::SiftResult&&) {
    ++calls;
    gate.pass();  // frame 0 is not delivered until the gate opens: the pool stays full
  });
  ASSERT_TRUE(pool.submit(vision::SiftJob{image, 0}));
  ASSERT_TRUE(pool.submit(vision::SiftJob{image, 1}));
  bool third = true;
  std::thread submitter([&] { third = pool.submit(vision::SiftJob{image, 2}); });
  pool.stop();
  submitter.join();
  EXPECT_FALSE(third) << "a submit into a full pool cannot succeed before frame 0 is delivered";
  EXPECT_FALSE(pool.submit(vision::SiftJob{image, 3})) << "a stopped pool takes nothing";
  pool.waitIdle();  // returns at once when stopped
  gate.open();
  EXPECT_LE(calls.load(), 1);
}

TEST(SiftWorkerPool, DestructionWithPendingJobsReturnsAndReleasesEveryPayload) {
  const cv::Mat image = syntheticTexture(cv::Size(320, 240), 12);
  const auto token = std::make_shared<int>(0);
  vision::SiftWorkerPoolConfig c;
  c.workers = 2;
  c.max_pending = 20;
  std::vector<std::uint64_t> sequences;
  {
    vision::SiftWorkerPool pool(c, [&](vision::SiftResult&& r) { sequences.push_back(r.sequence); });
    for (int i = 0; i < 20; ++i) ASSERT_TRUE(pool.submit(vision::SiftJob{image, token}));
  }  // the destructor drops what was not delivered
  EXPECT_EQ(token.use_count(), 1) << "every job's payload is released";
  ASSERT_LE(sequences.size(), 20u);
  for (std::size_t i = 0; i < sequences.size(); ++i) EXPECT_EQ(sequences[i], i) << "what was delivered is in order";
}

TEST(SiftWorkerPool, ConcurrentSubmittersEachGetOneResultPerFrame) {
  const cv::Mat image = syntheticTexture(cv::Size(64, 64), 13);
  vision::SiftWorkerPoolConfig c;
  c.workers = 2;
  c.max_pending = 3;
  Collector collector;
  {
    vision::SiftWorkerPool pool(c, collector.callback());
    std::vector<std::thread> submitters;
    for (int t = 0; t < 3; ++t) {
      submitters.emplace_back([&pool, &image, t] {
        for (int i = 0; i < 10; ++i) pool.submit(vision::SiftJob{image, 100 * t + i});
      });
    }
    for (std::thread& s : submitters) s.join();
    pool.waitIdle();
  }
  const std::vector<Delivered> got = collector.take();
  ASSERT_EQ(got.size(), 30u);
  std::vector<int> next(3, 0);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].sequence, i);
    const int t = got[i].index / 100;
    EXPECT_EQ(got[i].index % 100, next[t]++) << "each submitter's frames in its order";
  }
}
