#include "visual_collision_learning/vision/noise_feature_store.h"

#include "visual_collision_learning/common/atomic_file.h"
#include "visual_collision_learning/common/checksum.h"

#include <opencv2/core/hal/hal.hpp>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace visual_collision_learning {
namespace vision {

namespace {

constexpr char kMagic[8] = {'V', 'C', 'L', 'N', 'O', 'I', 'S', 'E'};
constexpr std::uint32_t kVersion = 2;  // 2: the standard FNV-1a offset basis (1 had a digit missing)
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8;
constexpr std::size_t kRecordBytes = 5 * 4 + 4 + kDescriptorSize * 4;
constexpr std::size_t kChecksumBytes = 8;


// The format is little-endian; so is every platform this package builds on (x86-64, aarch64).
template <typename T>
void put(std::vector<unsigned char>& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.insert(out.end(), bytes, bytes + sizeof(T));
}

template <typename T>
T get(const std::vector<unsigned char>& in, std::size_t& offset) {
  T value;
  std::memcpy(&value, in.data() + offset, sizeof(T));
  offset += sizeof(T);
  return value;
}

void checkDescriptor(const cv::Mat& descriptor) {
  if (descriptor.type() != CV_32F || descriptor.total() != static_cast<std::size_t>(kDescriptorSize) ||
      !descriptor.isContinuous()) {
    std::ostringstream s;
    s << "NoiseFeatureStore: a query descriptor must be a continuous 1 x " << kDescriptorSize << " CV_32F matrix, got "
      << descriptor.rows << " x " << descriptor.cols << " of type " << descriptor.type();
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

NoiseFeatureStore::NoiseFeatureStore(const NoiseStoreLimits& limits)
    : limits_(limits), descriptors_(0, kDescriptorSize, CV_32F), rng_(limits.seed) {}

void NoiseFeatureStore::setLimits(const NoiseStoreLimits& limits) {
  limits_ = limits;
  rng_.seed(limits.seed);
  cells_.clear();
  for (std::size_t e = 0; e < keypoints_.size(); ++e) index(e);
}

std::int64_t NoiseFeatureStore::cellOf(float x, float y) const {
  const double c = limits_.dedup_px > 0 ? limits_.dedup_px : 1.0;
  const auto cx = static_cast<std::int64_t>(std::floor(x / c)), cy = static_cast<std::int64_t>(std::floor(y / c));
  return cx * 1000003 + cy;
}

void NoiseFeatureStore::index(std::size_t entry) {
  if (limits_.dedup_px > 0) cells_[cellOf(keypoints_[entry].x, keypoints_[entry].y)].push_back(entry);
}

void NoiseFeatureStore::unindex(std::size_t entry) {
  if (limits_.dedup_px <= 0) return;
  auto it = cells_.find(cellOf(keypoints_[entry].x, keypoints_[entry].y));
  if (it == cells_.end()) return;
  std::vector<std::size_t>& v = it->second;
  v.erase(std::remove(v.begin(), v.end(), entry), v.end());
}

bool NoiseFeatureStore::isDuplicate(const Keypoint& k, const float* d) const {
  if (limits_.dedup_px <= 0) return false;
  const double c = limits_.dedup_px;
  const auto cx = static_cast<std::int64_t>(std::floor(k.x / c)), cy = static_cast<std::int64_t>(std::floor(k.y / c));
  const double r2 = c * c, t2 = limits_.dedup_distance * limits_.dedup_distance;
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      auto it = cells_.find((cx + dx) * 1000003 + (cy + dy));
      if (it == cells_.end()) continue;
      for (std::size_t e : it->second) {
        const Keypoint& o = keypoints_[e];
        const double px = o.x - k.x, py = o.y - k.y;
        if (px * px + py * py <= r2 && cv::hal::normL2Sqr_(d, descriptors_.ptr<float>(static_cast<int>(e)), kDescriptorSize) < t2) {
          return true;
        }
      }
    }
  }
  return false;
}

void NoiseFeatureStore::add(const FeatureSet& features, const std::vector<int>& indices) {
  const std::string bad = features.validationError();
  if (!bad.empty()) throw std::invalid_argument("NoiseFeatureStore::add: " + bad);
  for (int i : indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= features.size()) {
      std::ostringstream s;
      s << "NoiseFeatureStore::add: index " << i << " is out of range [0, " << features.size() << ")";
      throw std::invalid_argument(s.str());
    }
  }
  for (int i : indices) {
    ++offered_;
    const Keypoint& k = features.keypoints[i];
    const float* d = features.descriptors.ptr<float>(i);
    if (isDuplicate(k, d)) {
      ++duplicates_;
      continue;
    }
    ++candidates_;
    if (limits_.max_entries == 0 || keypoints_.size() < limits_.max_entries) {
      keypoints_.push_back(k);
      descriptors_.push_back(features.descriptors.row(i));
      index(keypoints_.size() - 1);
      continue;
    }
    // Reservoir sampling: the candidate replaces a random entry with probability max_entries / candidates.
    const std::size_t j = static_cast<std::size_t>(rng_() % candidates_);
    if (j >= limits_.max_entries) continue;
    unindex(j);
    keypoints_[j] = k;
    features.descriptors.row(i).copyTo(descriptors_.row(static_cast<int>(j)));
    index(j);
  }
}

void NoiseFeatureStore::clear() {
  keypoints_.clear();
  descriptors_ = cv::Mat(0, kDescriptorSize, CV_32F);
  cells_.clear();
  rng_.seed(limits_.seed);
  offered_ = duplicates_ = candidates_ = 0;
}

double NoiseFeatureStore::nearestDistance(const cv::Mat& descriptor) const {
  checkDescriptor(descriptor);
  const float* q = descriptor.ptr<float>();
  float best = std::numeric_limits<float>::infinity();
  for (int r = 0; r < descriptors_.rows; ++r) {
    best = std::min(best, cv::hal::normL2Sqr_(q, descriptors_.ptr<float>(r), kDescriptorSize));
  }
  return std::sqrt(static_cast<double>(best));
}

bool NoiseFeatureStore::isNoise(const cv::Mat& descriptor, double threshold) const {
  checkDescriptor(descriptor);
  if (!(threshold > 0.0)) return false;
  const float* q = descriptor.ptr<float>();
  const double t2 = threshold * threshold;
  for (int r = 0; r < descriptors_.rows; ++r) {
    if (cv::hal::normL2Sqr_(q, descriptors_.ptr<float>(r), kDescriptorSize) < t2) return true;
  }
  return false;
}

void NoiseFeatureStore::save(const std::string& path) const {
  std::vector<unsigned char> bytes;
  bytes.reserve(kHeaderBytes + size() * kRecordBytes + kChecksumBytes);
  bytes.insert(bytes.end(), kMagic, kMagic + sizeof(kMagic));
  put<std::uint32_t>(bytes, kVersion);
  put<std::uint32_t>(bytes, static_cast<std::uint32_t>(kDescriptorSize));
  put<std::uint64_t>(bytes, static_cast<std::uint64_t>(size()));
  for (std::size_t i = 0; i < size(); ++i) {
    const Keypoint& k = keypoints_[i];
    put<float>(bytes, k.x);
    put<float>(bytes, k.y);
    put<float>(bytes, k.size);
    put<float>(bytes, k.angle);
    put<float>(bytes, k.response);
    put<std::int32_t>(bytes, static_cast<std::int32_t>(k.octave));
    const float* d = descriptors_.ptr<float>(static_cast<int>(i));
    for (int c = 0; c < kDescriptorSize; ++c) put<float>(bytes, d[c]);
  }
  put<std::uint64_t>(bytes, fnv1a64(bytes.data(), bytes.size()));

  try {
    writeFileAtomically(path, std::string(bytes.begin(), bytes.end()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("NoiseFeatureStore::save: ") + e.what());
  }
}

NoiseFeatureStore NoiseFeatureStore::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw NoiseStoreFileError(path, std::string("cannot open for reading: ") + std::strerror(errno));
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw NoiseStoreFileError(path, "read error");

  std::ostringstream why;
  if (bytes.size() < kHeaderBytes + kChecksumBytes) {
    why << "truncated: " << bytes.size() << " bytes, shorter than the " << kHeaderBytes + kChecksumBytes
        << "-byte header and checksum";
    throw NoiseStoreFileError(path, why.str());
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw NoiseStoreFileError(path, "not a noise feature store (the file does not start with \"VCLNOISE\")");
  }
  std::size_t offset = sizeof(kMagic);
  const auto version = get<std::uint32_t>(bytes, offset);
  const auto width = get<std::uint32_t>(bytes, offset);
  const auto count = get<std::uint64_t>(bytes, offset);
  if (version != kVersion) {
    why << "unsupported format version " << version << " (this build reads version " << kVersion << ")";
    throw NoiseStoreFileError(path, why.str());
  }
  if (width != static_cast<std::uint32_t>(kDescriptorSize)) {
    why << "descriptor size " << width << ", expected " << kDescriptorSize;
    throw NoiseStoreFileError(path, why.str());
  }
  const std::uint64_t max_count = (bytes.size() - kHeaderBytes - kChecksumBytes) / kRecordBytes;
  if (count > max_count || kHeaderBytes + count * kRecordBytes + kChecksumBytes != bytes.size()) {
    why << "truncated or padded: the header announces " << count << " features ("
        << (count <= max_count + 1 ? std::to_string(kHeaderBytes + count * kRecordBytes + kChecksumBytes) + " bytes"
                                   : std::string("more than the file holds"))
        << "), the file has " << bytes.size() << " bytes";
    throw NoiseStoreFileError(path, why.str());
  }
  std::size_t checksum_offset = bytes.size() - kChecksumBytes;
  const auto stored = get<std::uint64_t>(bytes, checksum_offset);
  const std::uint64_t actual = fnv1a64(bytes.data(), bytes.size() - kChecksumBytes);
  if (stored != actual) throw NoiseStoreFileError(path, "checksum mismatch: the file is corrupt or was edited");

  NoiseFeatureStore store;
  store.keypoints_.resize(static_cast<std::size_t>(count));
  store.descriptors_.create(static_cast<int>(count), kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < count; ++i) {
    Keypoint& k = store.keypoints_[i];
    k.x = get<float>(bytes, offset);
    k.y = get<float>(bytes, offset);
    k.size = get<float>(bytes, offset);
    k.angle = get<float>(bytes, offset);
    k.response = get<float>(bytes, offset);
    k.octave = get<std::int32_t>(bytes, offset);
    float* d = store.descriptors_.ptr<float>(static_cast<int>(i));
    for (int c = 0; c < kDescriptorSize; ++c) d[c] = get<float>(bytes, offset);
  }
  store.setLimits(store.limits_);  // indexes what was read
  return store;
}

}  // namespace vision
}  // namespace visual_collision_learning
