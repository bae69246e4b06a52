#include "visual_collision_learning/collision/collision_feature_memory.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <opencv2/core/hal/hal.hpp>

#include "visual_collision_learning/collision/config_error.h"
#include "visual_collision_learning/common/atomic_file.h"
#include "visual_collision_learning/common/text_model_file.h"

namespace visual_collision_learning {
namespace collision {

namespace {

const char kHeaderComment[] =
    "# visual_collision_learning collision-relevant features (paper Sec. 3.3): x, y, size, body in px; angle in deg; "
    "q, dq in rad; d: the SIFT descriptor";
const char kEntryPrefix[] = "  - {";

std::uint64_t nextRevision() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

void putPair(std::string& out, const Eigen::Vector2d& v) {
  out += '[';
  appendNumber(out, v.x());
  out += ", ";
  appendNumber(out, v.y());
  out += ']';
}

/// "[<double>, <double>]" on the shared line reader.
Eigen::Vector2d pair(TextLineReader& r) {
  r.expect("[");
  Eigen::Vector2d v;
  v.x() = r.number<double>();
  r.expect(", ");
  v.y() = r.number<double>();
  r.expect("]");
  return v;
}

}  // namespace

CollisionFeature CollisionFeature::fromFrame(const vision::FeatureSet& frame, int i, const Eigen::Vector2d& q,
                                             const Eigen::Vector2d& dq, const Eigen::Vector2d& body_px) {
  const std::string bad = frame.validationError();
  if (!bad.empty()) throw std::invalid_argument("CollisionFeature::fromFrame: " + bad);
  if (i < 0 || static_cast<std::size_t>(i) >= frame.size()) {
    throw std::invalid_argument("CollisionFeature::fromFrame: index " + std::to_string(i) + " is outside the frame's " +
                                std::to_string(frame.size()) + " keypoints");
  }
  CollisionFeature f;
  const float* d = frame.descriptors.ptr<float>(i);
  std::copy(d, d + vision::kDescriptorSize, f.descriptor.begin());
  f.keypoint = frame.keypoints[static_cast<std::size_t>(i)];
  f.q = q;
  f.dq = dq;
  f.body_px = body_px;
  return f;
}

std::string CollisionFeature::validationError() const {
  const vision::Keypoint& k = keypoint;
  if (!std::isfinite(k.x) || !std::isfinite(k.y) || !std::isfinite(k.size) || !std::isfinite(k.angle) ||
      !std::isfinite(k.response)) {
    return "a non-finite keypoint value";
  }
  if (!q.allFinite() || !dq.allFinite() || !body_px.allFinite()) return "a non-finite q, dq or body position";
  for (float v : descriptor) {
    if (!std::isfinite(v)) return "a non-finite descriptor value";
  }
  return std::string();
}

void CollisionMemoryConfig::validate() const {
  if (!(dedup_distance >= 0.0 && dedup_distance <= 1e4)) {
    throw ConfigError("collision.memory.dedup_distance", mustBe("in [0, 1e4]", dedup_distance));
  }
  if (!(dedup_px >= 0.0 && dedup_px <= 1e5))
    throw ConfigError("collision.memory.dedup_px", mustBe("in [0, 1e5]", dedup_px));
  if (max_entries < 1 || max_entries > 1000000) {
    throw ConfigError("collision.memory.max_entries", mustBe("in [1, 1000000]", max_entries));
  }
}

CollisionFeatureMemory::CollisionFeatureMemory(const CollisionMemoryConfig& config) : config_(config) {
  config_.validate();
  touch();
}

void CollisionFeatureMemory::touch() { revision_ = nextRevision(); }

const CollisionFeature& CollisionFeatureMemory::entry(std::size_t i) const {
  if (i >= entries_.size()) {
    throw std::out_of_range("CollisionFeatureMemory::entry: " + std::to_string(i) +
                            " >= " + std::to_string(entries_.size()));
  }
  return entries_[i];
}

bool CollisionFeatureMemory::isDuplicate(const CollisionFeature& f) const {
  if (!(config_.dedup_distance > 0.0)) return false;
  const double px2 = config_.dedup_px * config_.dedup_px;
  const float d2 = static_cast<float>(config_.dedup_distance * config_.dedup_distance);
  for (const CollisionFeature& e : entries_) {
    const double dx = static_cast<double>(e.keypoint.x) - f.keypoint.x;
    const double dy = static_cast<double>(e.keypoint.y) - f.keypoint.y;
    if (dx * dx + dy * dy > px2) continue;
    if (cv::hal::normL2Sqr_(e.descriptor.data(), f.descriptor.data(), vision::kDescriptorSize) < d2) return true;
  }
  return false;
}

bool CollisionFeatureMemory::add(const CollisionFeature& feature) {
  const std::string bad = feature.validationError();
  if (!bad.empty()) throw std::invalid_argument("CollisionFeatureMemory::add: " + bad);
  if (isDuplicate(feature)) return false;
  entries_.push_back(feature);
  while (entries_.size() > static_cast<std::size_t>(config_.max_entries)) {
    entries_.pop_front();
    ++dropped_by_cap_;
  }
  touch();
  return true;
}

void CollisionFeatureMemory::clear() {
  entries_.clear();
  touch();
}

void CollisionFeatureMemory::save(const std::string& path) const {
  std::string out;
  out.reserve(300 + entries_.size() * (200 + 12 * vision::kDescriptorSize));
  out += kHeaderComment;
  out += "\nformat: ";
  out += kCollisionFeatureFormat;
  out += "\nversion: " + std::to_string(kCollisionFeatureFormatVersion);
  out += "\ndescriptor_size: " + std::to_string(vision::kDescriptorSize);
  out += "\ncount: " + std::to_string(entries_.size());
  out += "\nentries:\n";
  for (const CollisionFeature& e : entries_) {
    const vision::Keypoint& k = e.keypoint;
    out += kEntryPrefix;
    out += "x: ";
    appendNumber(out, k.x);
    out += ", y: ";
    appendNumber(out, k.y);
    out += ", size: ";
    appendNumber(out, k.size);
    out += ", angle: ";
    appendNumber(out, k.angle);
    out += ", response: ";
    appendNumber(out, k.response);
    out += ", octave: " + std::to_string(k.octave) + ", q: ";
    putPair(out, e.q);
    out += ", dq: ";
    putPair(out, e.dq);
    out += ", body: ";
    putPair(out, e.body_px);
    out += ", d: ";
    appendNumberList(out, e.descriptor.data(), e.descriptor.size());
    out += "}\n";
  }
  appendChecksumLine(out);
  writeModelFile(path, out);
}

CollisionFeatureMemory CollisionFeatureMemory::load(const std::string& path, const CollisionMemoryConfig& config) {
  config.validate();
  const TextFileErrorFactory errors = textFileErrorOf<CollisionMemoryFileError>(path);
  const std::string bytes = readTextModelFile(path, errors);
  TextFileLines lines(bytes, errors);

  lines.takeFormatLine("collision feature", kCollisionFeatureFormat);
  lines.checkVersion(lines.takeKeyInteger("version: "), kCollisionFeatureFormatVersion);
  const long long width = lines.takeKeyInteger("descriptor_size: ");
  if (width != vision::kDescriptorSize) {
    throw CollisionMemoryFileError(
        path, "descriptor size " + std::to_string(width) + ", expected " + std::to_string(vision::kDescriptorSize));
  }
  const long long count = lines.takeKeyInteger("count: ");
  if (count < 0) throw CollisionMemoryFileError(path, "negative count " + std::to_string(count));
  {
    TextLineReader r = lines.reader(lines.take("the 'entries:' line"));
    r.expect("entries:");
    r.end();
  }

  CollisionFeatureMemory memory(config);
  for (long long k = 0; k < count; ++k) {
    if (lines.hasNext() && !startsWith(lines.peek(), kEntryPrefix)) {
      throw CollisionMemoryFileError(path, "wrong count: " + std::to_string(k) + " entry lines, count is " +
                                               std::to_string(count) + " (line " + std::to_string(lines.next() + 1) +
                                               " is not an entry)");
    }
    TextLineReader r = lines.reader(lines.take("entry line " + std::to_string(k + 1) + " of " + std::to_string(count)));
    CollisionFeature f;
    r.expect(kEntryPrefix);
    r.expect("x: ");
    f.keypoint.x = r.number<float>();
    r.expect(", y: ");
    f.keypoint.y = r.number<float>();
    r.expect(", size: ");
    f.keypoint.size = r.number<float>();
    r.expect(", angle: ");
    f.keypoint.angle = r.number<float>();
    r.expect(", response: ");
    f.keypoint.response = r.number<float>();
    r.expect(", octave: ");
    const long long octave = r.number<long long>();
    if (octave < std::numeric_limits<int>::min() || octave > std::numeric_limits<int>::max()) {
      r.fail("octave " + std::to_string(octave) + " is out of range");
    }
    f.keypoint.octave = static_cast<int>(octave);
    r.expect(", q: ");
    f.q = pair(r);
    r.expect(", dq: ");
    f.dq = pair(r);
    r.expect(", body: ");
    f.body_px = pair(r);
    r.expect(", d: ");
    r.numberList(f.descriptor.data(), f.descriptor.size());
    r.expect("}");
    r.end();
    memory.entries_.push_back(f);
  }
  if (lines.hasNext() && startsWith(lines.peek(), kEntryPrefix)) {
    throw CollisionMemoryFileError(path, "wrong count: more entry lines than count = " + std::to_string(count));
  }
  lines.takeChecksumLine();
  if (memory.entries_.size() > static_cast<std::size_t>(config.max_entries)) {
    throw CollisionMemoryFileError(
        path, "holds " + std::to_string(memory.entries_.size()) +
                  " entries, more than collision.memory.max_entries = " + std::to_string(config.max_entries));
  }
  memory.touch();
  return memory;
}

}  // namespace collision
}  // namespace visual_collision_learning
