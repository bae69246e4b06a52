#include "visual_collision_learning/vision/body_model.h"

#include "visual_collision_learning/common/atomic_file.h"
#include "visual_collision_learning/common/text_model_file.h"
#include "visual_collision_learning/vision/config_error.h"

#include <opencv2/features2d.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <map>

namespace visual_collision_learning {
namespace vision {
namespace {

constexpr char kBodyModelFormat[] = "vcl_body_model";
constexpr long long kBodyModelFormatVersion = 2;  // 2: the image size
constexpr char kHeaderComment[] =
    "# visual_collision_learning body model: the features of one rigid part of the arm, in the part's own frame\n"
    "# (the image coordinates of the training frame it was built around), and its reference point.";
constexpr char kEntryPrefix[] = "  - {";

/// In [-pi, pi]; NaN for a non-finite angle (a loop would never end for inf or a huge value).
double wrapAngle(double a) { return std::remainder(a, 2 * M_PI); }

cv::Point2d rotate(const cv::Point2d& p, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * p.x - s * p.y, s * p.x + c * p.y};
}

bool finite(const cv::Point2d& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

}  // namespace

cv::Mat descriptorMatrix(const std::vector<BodyModelEntry>& entries) {
  cv::Mat d(static_cast<int>(entries.size()), kDescriptorSize, CV_32F);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    std::copy(entries[i].descriptor.begin(), entries[i].descriptor.end(), d.ptr<float>(static_cast<int>(i)));
  }
  return d;
}

void BodyLocalizationParams::validate() const {
  const std::string p = "localization.";
  if (!(ratio > 0 && ratio <= 1)) throw ConfigError(p + "ratio", mustBe("in (0, 1]", ratio));
  if (!(max_descriptor_distance > 0 && std::isfinite(max_descriptor_distance))) {
    throw ConfigError(p + "max_descriptor_distance", mustBe("> 0", max_descriptor_distance));
  }
  if (!(vote_radius_px > 0 && vote_radius_px < 1000)) throw ConfigError(p + "vote_radius_px", mustBe("in (0, 1000) px", vote_radius_px));
  if (!(vote_angle_deg > 0 && vote_angle_deg <= 180)) throw ConfigError(p + "vote_angle_deg", mustBe("in (0, 180] deg", vote_angle_deg));
  if (!(inlier_px > 0 && inlier_px < 100)) throw ConfigError(p + "inlier_px", mustBe("in (0, 100) px", inlier_px));
  if (!(min_votes >= 2 && min_votes <= 1000)) throw ConfigError(p + "min_votes", mustBe("in [2, 1000]", min_votes));
  if (!(max_scale_change >= 1 && max_scale_change < 10)) {
    throw ConfigError(p + "max_scale_change", mustBe("in [1, 10)", max_scale_change));
  }
}

cv::Point2d Similarity2d::apply(const cv::Point2d& p) const { return scale * rotate(p, theta) + t; }

Similarity2d Similarity2d::inverse() const {
  Similarity2d inv;
  inv.scale = 1.0 / scale;
  inv.theta = -theta;
  inv.t = -inv.scale * rotate(t, -theta);
  return inv;
}

bool fitSimilarity(const std::vector<cv::Point2d>& from, const std::vector<cv::Point2d>& to, Similarity2d& out) {
  if (from.size() != to.size() || from.size() < 2) return false;
  // In complex numbers the fit is one division: c = sum(conj(u) w) / sum(|u|^2) over the centred points.
  using C = std::complex<double>;
  C mu_from(0, 0), mu_to(0, 0);
  for (std::size_t k = 0; k < from.size(); ++k) {
    mu_from += C(from[k].x, from[k].y);
    mu_to += C(to[k].x, to[k].y);
  }
  mu_from /= static_cast<double>(from.size());
  mu_to /= static_cast<double>(to.size());
  C num(0, 0);
  double den = 0;
  for (std::size_t k = 0; k < from.size(); ++k) {
    const C u = C(from[k].x, from[k].y) - mu_from, w = C(to[k].x, to[k].y) - mu_to;
    num += std::conj(u) * w;
    den += std::norm(u);
  }
  if (!(den > 1e-9) || !(std::abs(num) > 1e-12)) return false;
  const C c = num / den;
  const C t = mu_to - c * mu_from;
  out.scale = std::abs(c);
  out.theta = std::arg(c);
  out.t = {t.real(), t.imag()};
  return std::isfinite(out.scale) && std::isfinite(out.theta) && finite(out.t);
}

PartFit fitPart(const std::vector<BodyModelEntry>& model, const cv::Mat& model_descriptors, const cv::Point2d& reference,
                const FeatureSet& frame, const BodyLocalizationParams& params) {
  PartFit fit;
  if (model.empty()) {
    fit.reason = "the body model is empty";
    return fit;
  }
  const std::string bad = frame.validationError();
  if (!bad.empty()) {
    fit.reason = "malformed frame: " + bad;
    return fit;
  }
  if (frame.empty()) {
    fit.reason = "no keypoints in the frame";
    return fit;
  }
  // Model -> frame, ratio test; a frame keypoint keeps only its closest model entry.
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(model_descriptors, frame.descriptors, knn, 2);
  std::map<int, cv::DMatch> by_frame;
  for (const auto& candidates : knn) {
    if (candidates.empty()) continue;
    const cv::DMatch& best = candidates[0];
    if (!(best.distance <= params.max_descriptor_distance)) continue;
    if (candidates.size() > 1 && !(best.distance < params.ratio * candidates[1].distance)) continue;
    auto it = by_frame.find(best.trainIdx);
    if (it == by_frame.end() || best.distance < it->second.distance) by_frame[best.trainIdx] = best;
  }
  struct Vote {
    int model, frame;
    cv::Point2d at;  ///< where it puts the reference point
    double theta;    ///< the part's rotation it implies
  };
  std::vector<Vote> votes;
  votes.reserve(by_frame.size());
  for (const auto& [f, m] : by_frame) {
    const BodyModelEntry& e = model[static_cast<std::size_t>(m.queryIdx)];
    const Keypoint& k = frame.keypoints[static_cast<std::size_t>(f)];
    // OpenCV's SIFT orientation turns with the image content by the same angle as the similarity's theta.
    const double theta = wrapAngle((k.angle - e.angle_deg) * M_PI / 180.0);
    votes.push_back({m.queryIdx, f, cv::Point2d(k.x, k.y) + rotate(reference - e.position, theta), theta});
  }
  fit.votes = static_cast<int>(votes.size());
  // The mode: the vote with the most agreeing votes (ties: the first, so the result is deterministic).
  const double r2 = params.vote_radius_px * params.vote_radius_px;
  const double max_dtheta = params.vote_angle_deg * M_PI / 180.0;
  auto agree = [&](const Vote& a, const Vote& b) {
    const cv::Point2d d = a.at - b.at;
    return d.dot(d) <= r2 && std::abs(wrapAngle(a.theta - b.theta)) <= max_dtheta;
  };
  std::size_t best = 0;
  int best_count = 0;
  for (std::size_t a = 0; a < votes.size(); ++a) {
    int count = 0;
    for (const Vote& b : votes) count += agree(votes[a], b) ? 1 : 0;
    if (count > best_count) {
      best_count = count;
      best = a;
    }
  }
  if (best_count < params.min_votes) {
    fit.reason = "only " + std::to_string(best_count) + " of " + std::to_string(votes.size()) +
                 " votes agree (need " + std::to_string(params.min_votes) + ")";
    return fit;
  }
  std::vector<const Vote*> agreeing;
  for (const Vote& v : votes) {
    if (agree(votes[best], v)) agreeing.push_back(&v);
  }
  // Refine on positions only (orientations are the noisy part), then take every vote the fit explains.
  Similarity2d t;
  auto fitOn = [&](const std::vector<const Vote*>& set) {
    std::vector<cv::Point2d> from, to;
    for (const Vote* v : set) {
      from.push_back(model[static_cast<std::size_t>(v->model)].position);
      const Keypoint& k = frame.keypoints[static_cast<std::size_t>(v->frame)];
      to.emplace_back(k.x, k.y);
    }
    if (fitSimilarity(from, to, t)) return true;
    fit.reason = "the agreeing votes are degenerate (their features coincide)";
    return false;
  };
  bool settled = false;
  for (int iteration = 0; iteration < 3 && !settled; ++iteration) {
    if (!fitOn(agreeing)) return fit;
    if (t.scale > params.max_scale_change || t.scale < 1.0 / params.max_scale_change) {
      fit.reason = "the fit scales the part by " + std::to_string(t.scale) + " (limit " +
                   std::to_string(params.max_scale_change) + ")";
      return fit;
    }
    std::vector<const Vote*> next;
    for (const Vote& v : votes) {
      const Keypoint& k = frame.keypoints[static_cast<std::size_t>(v.frame)];
      const cv::Point2d d = t.apply(model[static_cast<std::size_t>(v.model)].position) - cv::Point2d(k.x, k.y);
      if (d.dot(d) <= params.inlier_px * params.inlier_px) next.push_back(&v);
    }
    if (static_cast<int>(next.size()) < params.min_votes) {
      fit.reason = "only " + std::to_string(next.size()) + " matches agree with the fit (need " +
                   std::to_string(params.min_votes) + ")";
      return fit;
    }
    settled = next == agreeing;
    agreeing = std::move(next);
  }
  // The transform must belong to the final agreeing set also when the refinement had not settled.
  if (!settled && !fitOn(agreeing)) return fit;
  fit.found = true;
  fit.transform = t;
  for (const Vote* v : agreeing) fit.inliers.emplace_back(v->model, v->frame);
  std::sort(fit.inliers.begin(), fit.inliers.end());
  return fit;
}

BodyModel::BodyModel(std::vector<BodyModelEntry> entries, const cv::Point2d& reference, double typical_inliers,
                     const BodyLocalizationParams& params)
    : entries_(std::move(entries)), reference_(reference), typical_inliers_(typical_inliers) {
  if (entries_.empty()) throw std::invalid_argument("BodyModel: no entries");
  if (!finite(reference_)) throw std::invalid_argument("BodyModel: non-finite reference point");
  if (!(typical_inliers_ >= 1 && std::isfinite(typical_inliers_))) {
    throw std::invalid_argument("BodyModel: typical_inliers must be >= 1");
  }
  for (const BodyModelEntry& e : entries_) {
    if (!finite(e.position) || !std::isfinite(e.angle_deg) || !std::isfinite(e.size) || e.support < 1 ||
        !std::all_of(e.descriptor.begin(), e.descriptor.end(), [](float v) { return std::isfinite(v); })) {
      throw std::invalid_argument("BodyModel: an entry has a non-finite value or support < 1");
    }
  }
  descriptors_ = descriptorMatrix(entries_);
  setParams(params);
}

void BodyModel::setParams(const BodyLocalizationParams& params) {
  params.validate();
  params_ = params;
}

void BodyModel::setImageSize(const cv::Size& size) {
  const auto side = [](int v) { return v >= 0 && v <= 100000; };
  if (!side(size.width) || !side(size.height) || ((size.width == 0) != (size.height == 0))) {
    throw std::invalid_argument("image size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                                " is out of range (0x0 when not known, else each side in [1, 100000] px)");
  }
  image_size_ = size;
}

std::string BodyModel::imageSizeMismatch(const cv::Size& frame) const {
  if (image_size_.area() == 0 || frame.area() == 0 || image_size_ == frame) return "";
  return "for another camera: learnt on " + std::to_string(image_size_.width) + "x" + std::to_string(image_size_.height) +
         " images, these are " + std::to_string(frame.width) + "x" + std::to_string(frame.height);
}

BodyLocalization BodyModel::localize(const FeatureSet& frame) const {
  BodyLocalization out;
  const PartFit fit = fitPart(entries_, descriptors_, reference_, frame, params_);
  out.votes = fit.votes;
  if (!fit.found) {
    out.reason = fit.reason;
    return out;
  }
  out.found = true;
  out.position = fit.transform.apply(reference_);
  out.rotation_rad = fit.transform.theta;
  out.scale = fit.transform.scale;
  out.inliers = static_cast<int>(fit.inliers.size());
  for (const auto& [m, f] : fit.inliers) out.inlier_indices.push_back(f);
  std::sort(out.inlier_indices.begin(), out.inlier_indices.end());
  out.confidence = std::min(1.0, out.inliers / typical_inliers_);
  return out;
}

void BodyModel::save(const std::string& path) const {
  std::string out;
  out.reserve(400 + entries_.size() * (120 + 12 * kDescriptorSize));
  out += kHeaderComment;
  out += "\nformat: ";
  out += kBodyModelFormat;
  out += "\nversion: " + std::to_string(kBodyModelFormatVersion);
  out += "\ndescriptor_size: " + std::to_string(kDescriptorSize);
  out += "\nimage_size: [" + std::to_string(image_size_.width) + ", " + std::to_string(image_size_.height) + "]";
  out += "\nreference: [";
  appendNumber(out, reference_.x);
  out += ", ";
  appendNumber(out, reference_.y);
  out += "]\ntypical_inliers: ";
  appendNumber(out, typical_inliers_);
  out += "\ncount: " + std::to_string(entries_.size());
  out += "\nentries:\n";
  for (const BodyModelEntry& e : entries_) {
    out += kEntryPrefix;
    out += "x: ";
    appendNumber(out, e.position.x);
    out += ", y: ";
    appendNumber(out, e.position.y);
    out += ", angle: ";
    appendNumber(out, e.angle_deg);
    out += ", size: ";
    appendNumber(out, e.size);
    out += ", support: " + std::to_string(e.support) + ", d: [";
    for (int c = 0; c < kDescriptorSize; ++c) {
      if (c > 0) out += ", ";
      appendNumber(out, e.descriptor[static_cast<std::size_t>(c)]);
    }
    out += "]}\n";
  }
  appendChecksumLine(out);
  writeFileAtomically(path, out);
}

BodyModel BodyModel::load(const std::string& path, const BodyLocalizationParams& params) {
  params.validate();
  const TextFileErrorFactory errors = textFileErrorOf<BodyModelFileError>(path);
  const std::string bytes = readTextModelFile(path, errors);
  TextFileLines lines(bytes, errors);
  auto keyLine = [&](const char* key) {
    TextLineReader r = lines.reader(lines.take(std::string("the '") + key + "' line"));
    r.expect(key);
    return r;
  };
  lines.takeFormatLine("body model", kBodyModelFormat);
  lines.checkVersion(lines.takeKeyInteger("version: "), kBodyModelFormatVersion);
  const long long width = lines.takeKeyInteger("descriptor_size: ");
  if (width != kDescriptorSize) {
    throw BodyModelFileError(path, "descriptor size " + std::to_string(width) + ", expected " + std::to_string(kDescriptorSize));
  }
  cv::Size image_size;
  {
    TextLineReader r = keyLine("image_size: [");
    image_size.width = r.number<int>();
    r.expect(", ");
    image_size.height = r.number<int>();
    try {
      BodyModel().setImageSize(image_size);  // the range, before the checksum: as the other values of the header
    } catch (const std::invalid_argument& e) {
      r.fail(e.what());
    }
    r.expect("]");
    r.end();
  }
  cv::Point2d reference;
  {
    TextLineReader r = keyLine("reference: [");
    reference.x = r.number<double>();
    r.expect(", ");
    reference.y = r.number<double>();
    r.expect("]");
    r.end();
  }
  double typical = 0;
  {
    TextLineReader r = keyLine("typical_inliers: ");
    typical = r.number<double>();
    if (!(typical >= 1)) r.fail("typical_inliers must be >= 1");
    r.end();
  }
  const long long count = lines.takeKeyInteger("count: ");
  if (count < 1) throw BodyModelFileError(path, "count " + std::to_string(count) + ": a body model has at least one entry");
  {
    TextLineReader r = lines.reader(lines.take("the 'entries:' line"));
    r.expect("entries:");
    r.end();
  }
  std::vector<BodyModelEntry> entries;
  for (long long k = 0; k < count; ++k) {
    if (lines.hasNext() && !startsWith(lines.peek(), kEntryPrefix)) {
      throw BodyModelFileError(path, "wrong count: " + std::to_string(k) + " entry lines, count is " +
                                         std::to_string(count) + " (line " + std::to_string(lines.next() + 1) +
                                         " is not an entry)");
    }
    TextLineReader r = lines.reader(lines.take("entry line " + std::to_string(k + 1) + " of " + std::to_string(count)));
    BodyModelEntry e;
    r.expect(kEntryPrefix);
    r.expect("x: ");
    e.position.x = r.number<double>();
    r.expect(", y: ");
    e.position.y = r.number<double>();
    r.expect(", angle: ");
    e.angle_deg = r.number<double>();
    r.expect(", size: ");
    e.size = r.number<double>();
    r.expect(", support: ");
    const long long support = r.number<long long>();
    if (support < 1 || support > std::numeric_limits<int>::max()) r.fail("support must be >= 1");
    e.support = static_cast<int>(support);
    r.expect(", d: [");
    for (int c = 0; c < kDescriptorSize; ++c) {
      if (c > 0) r.expect(", ");
      e.descriptor[static_cast<std::size_t>(c)] = r.number<float>();
    }
    r.expect("]}");
    r.end();
    entries.push_back(e);
  }
  if (lines.hasNext() && startsWith(lines.peek(), kEntryPrefix)) {
    throw BodyModelFileError(path, "wrong count: more entry lines than count = " + std::to_string(count));
  }
  lines.takeChecksumLine();
  BodyModel model(std::move(entries), reference, typical, params);
  model.setImageSize(image_size);
  return model;
}

}  // namespace vision
}  // namespace visual_collision_learning
