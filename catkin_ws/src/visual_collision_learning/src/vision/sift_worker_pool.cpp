#include "visual_collision_learning/vision/sift_worker_pool.h"

#include "visual_collision_learning/vision/config_error.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace visual_collision_learning {
namespace vision {

void SiftWorkerPoolConfig::validate() const {
  sift.validate();
  if (workers < 0 || workers > 64) throw ConfigError("sift_pool.workers", mustBe("in [0, 64] (0: all cores)", workers));
  if (max_pending < 0) throw ConfigError("sift_pool.max_pending", mustBe(">= 0 (0: 2 * workers + 2)", max_pending));
}

SiftWorkerPool::SiftWorkerPool(const SiftWorkerPoolConfig& config, ResultCallback on_result)
    : on_result_(std::move(on_result)) {
  config.validate();
  if (!on_result_) throw std::invalid_argument("SiftWorkerPool: the result callback is empty");
  int workers = config.workers;
  if (workers == 0) workers = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  max_pending_ = config.max_pending > 0 ? config.max_pending : 2 * workers + 2;
  threads_.reserve(static_cast<std::size_t>(workers));
  try {
    // One extractor each, constructed apart: a copied SiftExtractor would share its cv::SIFT.
    for (int i = 0; i < workers; ++i) threads_.emplace_back(&SiftWorkerPool::run, this, SiftExtractor(config.sift));
  } catch (...) {
    stop();
    for (std::thread& t : threads_) t.join();
    throw;
  }
}

SiftWorkerPool::~SiftWorkerPool() {
  stop();
  for (std::thread& t : threads_) t.join();
}

bool SiftWorkerPool::submit(SiftJob job) {
  std::unique_lock<std::mutex> lock(mutex_);
  room_cv_.wait(
      lock, [this] { return stopped_ || next_sequence_ - next_delivery_ < static_cast<std::uint64_t>(max_pending_); });
  if (stopped_) return false;
  queue_.push_back(Queued{next_sequence_++, std::move(job)});
  lock.unlock();
  work_cv_.notify_one();
  return true;
}

void SiftWorkerPool::waitIdle() {
  std::unique_lock<std::mutex> lock(mutex_);
  room_cv_.wait(lock, [this] { return stopped_ || next_delivery_ == next_sequence_; });
}

void SiftWorkerPool::stop() {
  std::deque<Queued> discarded;
  std::map<std::uint64_t, SiftResult> dropped;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    discarded.swap(queue_);
    dropped.swap(done_);
  }
  work_cv_.notify_all();
  room_cv_.notify_all();
}  // the payloads are released here, outside the lock

void SiftWorkerPool::run(SiftExtractor extractor) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [this] { return stopped_ || !queue_.empty(); });
    if (stopped_) return;
    SiftResult r;
    {
      Queued q = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      r.sequence = q.sequence;
      r.payload = std::move(q.job.payload);
      r.image = std::move(q.job.image);
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      r.features = extractor.extract(r.image, &r.sift_ms);
    } catch (const std::exception& e) {
      r.error = e.what();
      if (r.error.empty()) r.error = "unnamed exception";
    } catch (...) {
      r.error = "unknown exception";
    }
    r.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    lock.lock();
    if (stopped_) {
      lock.unlock();  // the result is dropped, its payload released outside the lock
      return;
    }
    done_.emplace(r.sequence, std::move(r));
    deliverReady(lock);
  }
}

void SiftWorkerPool::deliverReady(std::unique_lock<std::mutex>& lock) {
  if (delivering_) return;  // that thread will find this result too: it looks again after each callback
  delivering_ = true;
  while (!stopped_) {
    const auto ready = done_.find(next_delivery_);
    if (ready == done_.end()) break;
    {
      SiftResult r = std::move(ready->second);
      done_.erase(ready);
      lock.unlock();
      on_result_(std::move(r));
    }  // the payload is released before the lock is taken again
    lock.lock();
    ++next_delivery_;
    room_cv_.notify_all();
  }
  delivering_ = false;
}

}  // namespace vision
}  // namespace visual_collision_learning
