# Where the body is, from the motion of SIFT features across one small motor command (paper Eq. 1-2).
Header header               # stamp and frame of the image after the command
uint32 id                   # the command's id
bool found
string reason               # why not, when not found
geometry_msgs/Point position   # cluster centroid, pixels (z = 0)
uint32[] members            # keypoint indices (into the after-frame's FeatureFrame) of the body cluster
float64 mean_displacement   # pixels: mean |v_i| over the members (the Eq. 2 score)
geometry_msgs/Vector3 displacement  # pixels: mean v_i over the members (z = 0), the body's motion
uint32 matched
uint32 unmatched
uint32[] unmatched_indices  # after-frame keypoints without a match
string matcher              # the matcher that produced it (body: the configured one; body_detector/compare: others)
float64 processing_ms       # matching, mean shift and selection time
