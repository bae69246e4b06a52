# Where the body is. On `body`: the motion cluster of SIFT features across one small motor command (paper
# Eq. 1-2). On `body/tracked`: the reference point of the learnt body model (one part of the arm), found by
# voting in the frame after the command; displacement is its motion from the frame before.
Header header               # stamp and frame of the image after the command
uint32 id                   # the command's id
bool found
string reason               # why not, when not found
geometry_msgs/Point position   # cluster centroid (body) or the model's reference point (body/tracked), pixels (z = 0)
uint32[] members            # keypoint indices (into the after-frame's FeatureFrame) of the cluster, or of the votes that agreed
float64 mean_displacement   # pixels: mean |v_i| over the members (the Eq. 2 score)
geometry_msgs/Vector3 displacement  # pixels: mean v_i over the members (z = 0), the body's motion
uint32 matched
uint32 unmatched
uint32[] unmatched_indices  # after-frame keypoints without a match
string matcher              # the matcher that produced it (body: the configured one; body_detector/compare: others)
float64 processing_ms       # matching, mean shift and selection time
float64 confidence          # body/tracked: agreeing votes over those of a typical training frame, in [0, 1]; body: 1 when found
