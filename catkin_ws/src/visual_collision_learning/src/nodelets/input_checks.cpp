#include "input_checks.h"

#include "feature_conversions.h"
#include "jacobian_conversions.h"

#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <sstream>
#include <vector>

namespace visual_collision_learning {

namespace {

/// "<name>[<i>] is <value>" for the first non-finite value, else "".
std::string firstNonFinite(const std::vector<double>& values, const char* name) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      std::ostringstream s;
      s << name << "[" << i << "] is " << values[i];
      return s.str();
    }
  }
  return "";
}

std::string nonFinite(double v, const char* name) {
  if (std::isfinite(v)) return "";
  std::ostringstream s;
  s << name << " is " << v;
  return s.str();
}

std::string stepProblem(const StepResult& step) {
  // A refused command moved nothing and is passed on, so that every learner answers it: its readings may be unknown
  // (NaN: the real arm's adapter had no joint states) and nobody reads them.
  if (!step.accepted) return "";
  for (const auto& [values, name] : {std::make_pair(&step.q_before, "q_before"), std::make_pair(&step.q_after, "q_after"),
                                     std::make_pair(&step.dq_commanded, "dq_commanded")}) {
    const std::string p = firstNonFinite(*values, name);
    if (!p.empty()) return p;
  }
  if (step.q_before.size() != 2 || step.q_after.size() != 2) {
    return "accepted with " + std::to_string(step.q_before.size()) + " + " + std::to_string(step.q_after.size()) +
           " joint readings (q_before + q_after), expected 2 + 2";
  }
  return "";
}

/// "command <id>: <problem>", or "" when there is none.
std::string ofCommand(std::uint32_t id, const std::string& problem) {
  return problem.empty() ? problem : "command " + std::to_string(id) + ": " + problem;
}

}  // namespace

std::string problemOf(const StepResult& step) { return ofCommand(step.id, stepProblem(step)); }

std::string jointCountProblem(const StepResult& step) {
  if (step.q_before.size() == 2 && step.q_after.size() == 2 && step.dq_commanded.size() == 2) return "";
  return ofCommand(step.id, std::to_string(step.q_before.size()) + " + " + std::to_string(step.q_after.size()) + " + " +
                                std::to_string(step.dq_commanded.size()) +
                                " values in q_before + q_after + dq_commanded, expected 2 each");
}

std::string problemOf(const MotorCommand& command) {
  if (command.mode != MotorCommand::RELATIVE && command.mode != MotorCommand::ABSOLUTE) {
    return ofCommand(command.id, "unknown mode " + std::to_string(command.mode) + " (0 RELATIVE, 1 ABSOLUTE)");
  }
  return ofCommand(command.id, firstNonFinite(command.q, "q"));
}

std::string problemOf(const BodyObservation& body) {
  if (!body.found) return "";  // not found: the numbers mean nothing and are not read
  for (const std::string& p :
       {nonFinite(body.position.x, "position.x"), nonFinite(body.position.y, "position.y"),
        nonFinite(body.displacement.x, "displacement.x"), nonFinite(body.displacement.y, "displacement.y"),
        nonFinite(body.mean_displacement, "mean_displacement"), nonFinite(body.confidence, "confidence")}) {
    if (!p.empty()) return ofCommand(body.id, p);
  }
  return "";
}

std::string problemOf(const sensor_msgs::JointState& joints) {
  if (!joints.name.empty() && joints.name.size() != joints.position.size()) {
    return std::to_string(joints.name.size()) + " names for " + std::to_string(joints.position.size()) + " positions";
  }
  for (const auto& [values, name] : {std::make_pair(&joints.position, "position"),
                                     std::make_pair(&joints.velocity, "velocity"), std::make_pair(&joints.effort, "effort")}) {
    const std::string p = firstNonFinite(*values, name);
    if (!p.empty()) return p;
  }
  return "";
}

std::string problemOf(const sensor_msgs::CameraInfo& info) {
  if (info.width == 0 || info.height == 0) {
    return "size " + std::to_string(info.width) + "x" + std::to_string(info.height) + " is empty";
  }
  if (!(std::isfinite(info.K[0]) && info.K[0] > 0 && std::isfinite(info.K[4]) && info.K[4] > 0)) {
    std::ostringstream s;
    s << "focal lengths K[0] = " << info.K[0] << ", K[4] = " << info.K[4] << " must be finite and > 0";
    return s.str();
  }
  return "";
}

std::string problemOf(const FeatureFrame& frame) {
  try {
    fromMessage(frame);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string problemOf(const JacobianGrid& grid) {
  try {
    fromMessage(grid);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string problemOf(const ReachGoal& goal) {
  if (!std::isfinite(goal.target.x) || !std::isfinite(goal.target.y)) {
    std::ostringstream s;
    s << "target (" << goal.target.x << ", " << goal.target.y << ") is not a finite pixel";
    return s.str();
  }
  return "";
}

std::string problemOf(const sensor_msgs::Image& image) {
  namespace enc = sensor_msgs::image_encodings;
  if (image.width == 0 || image.height == 0) {
    return "empty image (" + std::to_string(image.width) + "x" + std::to_string(image.height) + ")";
  }
  std::uint64_t bits_per_pixel = 0;
  try {
    bits_per_pixel = static_cast<std::uint64_t>(enc::numChannels(image.encoding)) * enc::bitDepth(image.encoding);
  } catch (const std::exception&) {
    return "unknown encoding '" + image.encoding + "'";
  }
  const std::uint64_t row_bytes = (bits_per_pixel * image.width + 7) / 8;
  if (image.step < row_bytes) {
    return "step " + std::to_string(image.step) + " is less than a row of " + std::to_string(image.width) + " " +
           image.encoding + " pixels (" + std::to_string(row_bytes) + " bytes)";
  }
  const std::uint64_t expected = static_cast<std::uint64_t>(image.step) * image.height;
  if (image.data.size() != expected) {
    return std::to_string(image.data.size()) + " data bytes, step x height = " + std::to_string(expected);
  }
  return "";
}

std::string imageProblem(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo* info) {
  namespace enc = sensor_msgs::image_encodings;
  const std::string layout = problemOf(image);
  if (!layout.empty()) return layout;
  const std::string& e = image.encoding;
  if (e != enc::RGB8 && e != enc::BGR8 && e != enc::MONO8) return "encoding '" + e + "' is not rgb8, bgr8 or mono8";
  if (info != nullptr && problemOf(*info).empty() && (image.width != info->width || image.height != info->height)) {
    return "size " + std::to_string(image.width) + "x" + std::to_string(image.height) + " differs from the camera_info's " +
           std::to_string(info->width) + "x" + std::to_string(info->height);
  }
  return "";
}

}  // namespace visual_collision_learning
