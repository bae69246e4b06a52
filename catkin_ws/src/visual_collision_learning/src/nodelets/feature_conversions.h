#pragma once

#include "param_reader.h"

#include "visual_collision_learning/BodyObservation.h"
#include "visual_collision_learning/FeatureFrame.h"
#include "visual_collision_learning/FeatureMatches.h"
#include "visual_collision_learning/StepResult.h"
#include "visual_collision_learning/vision/body_probe_detector.h"
#include "visual_collision_learning/vision/body_result.h"
#include "visual_collision_learning/vision/command_frame_pairer.h"
#include "visual_collision_learning/vision/feature_set.h"
#include "visual_collision_learning/vision/noise_feature_collector.h"

#include <stdexcept>
#include <vector>

namespace visual_collision_learning {

/// FeatureFrame <-> vision::FeatureSet. The descriptors of the set share no memory with the message.
void toMessage(const vision::FeatureSet& features, FeatureFrame& msg);
/// Throws std::invalid_argument naming the inconsistency (descriptor count or width) or the first non-finite value
/// (a keypoint's x, y, size, angle or response, a descriptor value).
vision::FeatureSet fromMessage(const FeatureFrame& msg);

/// Fills a BodyObservation (all but header and id) from a body result.
void toMessage(const vision::BodyResult& body, BodyObservation& msg);
/// Fills a BodyObservation (all but header and id) from one detector's body, with its matcher and time [ms].
void toMessage(const vision::ProbeDetection& detection, BodyObservation& msg);

/// The command as the frame pairer needs it: id, stamp [ns], joint readings and commanded displacement [rad].
/// A step is accepted only if the arm accepted it and reported two joints before and after; a driver that reports
/// no commanded displacement (a real arm's may not) gets the displacement seen, q_after - q_before.
vision::StepInfo toStepInfo(const StepResult& msg);

/// Fills matcher, before_indices and after_indices of a FeatureMatches (not header, id, before_stamp) from one
/// detector's accepted matches.
void toMessage(const vision::ProbeDetection& detection, FeatureMatches& msg);
/// The whole body_detector/matches message of one command: stamped as its after frame, with its id and the before
/// frame's stamp [ns].
FeatureMatchesPtr toMatchesMessage(const vision::ProbeDetection& detection, const std_msgs::Header& after,
                                   std::uint32_t id, std::int64_t before_stamp_ns);
/// The matches of a FeatureMatches, with distance 0 (the message carries none).
/// Throws std::invalid_argument when before_indices and after_indices differ in length.
std::vector<vision::Match> fromMessage(const FeatureMatches& msg);

/// The parameters of a body detector (the vision module's ROS face, as readScene is the simulator's): `matching`
/// (readMatchParams), `mean_shift` {kernel: flat|gaussian, displacement_bandwidth_px, position_bandwidth_px,
/// gaussian_support, max_iterations, convergence_tolerance, merge_distance}, min_cluster_size, min_motion_px and
/// motion_gate_px of `p`, each over the default of vision::BodyDetectorConfig, then validated. Other keys of `p` are
/// left to the caller's rejectUnknown(). Throws ParamError naming the parameter (wrong type, unknown key under
/// matching or mean_shift, bad kernel), ConfigError when a value is out of range.
vision::BodyDetectorConfig readBodyDetectorConfig(ParamReader& p);
/// The whole probe detector: readBodyDetectorConfig(p) as the primary, each of `compare_matchers` (its matching over
/// vision::MatchParams' defaults, the rest as the primary's) and max_joint_step. Throws as readBodyDetectorConfig.
vision::BodyProbeDetectorConfig readBodyProbeDetectorConfig(ParamReader& p);
/// One matcher's parameters (strategy, ratio, search_radius_px, max_displacement_px, consistency_*, guided*) over
/// `defaults`; throws ParamError on a wrong type or an unknown key, ConfigError on a bad strategy name.
vision::MatchParams readMatchParams(ParamReader& p, vision::MatchParams defaults);

/// noise_store_path, save_every and noise_store {max_entries, dedup_px, dedup_distance} over the defaults.
/// @throws ParamError on a wrong type; ConfigError (NoiseFeatureCollectorConfig::validate) on a bad range.
vision::NoiseFeatureCollectorConfig readNoiseCollectorConfig(ParamReader& p);

}  // namespace visual_collision_learning
