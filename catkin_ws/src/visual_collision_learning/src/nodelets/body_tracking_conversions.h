#pragma once

#include "param_reader.h"

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/vision/body_model_learner.h"
#include "visual_collision_learning/vision/body_tracker.h"

namespace visual_collision_learning {

/// The model to `path` (vision::BodyModel::save, atomic), making the folder first (a fresh results_dir/models), as
/// savePlanner does. @throws std::runtime_error naming the file.
void saveBodyModel(const vision::BodyModel& model, const std::string& path);

/// The `localization` section of the body tracker's parameters (absent keys keep the defaults).
/// @throws ParamError or ConfigError naming the parameter.
vision::BodyLocalizationParams readBodyLocalizationParams(ParamReader p);
/// The `learner` section, with the localization the learner aligns frames with.
vision::BodyModelLearnerConfig readBodyModelLearnerConfig(ParamReader p, const vision::BodyLocalizationParams& localization);

/// The topic of the body a learner follows, from its `body_source` parameter: "tracked" (the default) gives
/// "body/tracked", the tracked reference point; "cluster" gives "body", the paper's motion cluster (Eq. 1-2).
/// @throws ParamError for any other value.
std::string readBodyTopic(ParamReader& p);

/// Fills a BodyObservation (all but header and id) from a tracked body: matcher "tracked", mean_displacement
/// |displacement|, matched the votes, no unmatched keypoints (the model does not judge the rest of the frame).
void toMessage(const vision::TrackedBody& body, double processing_ms, BodyObservation& msg);

}  // namespace visual_collision_learning
