# The experiment: phases run in order by the ExperimentDriver (launch/experiment.launch phases:= picks).
# Units: radians, seconds, pixels.
experiment_driver:
  seed: 1                     # every random draw of the run follows from it; written to metrics.json
  step_timeout: 10.0
  body_acquisition:           # paper Sec. 4.2: P random postures, one small random command at each
    poses: 116
    min_step: 0.0349          # 2 deg
    max_step: 0.0873          # 5 deg
    body_timeout: 10.0
  jacobian_learning:          # paper Sec. 4.2: four tests at each node of the estimator's grid, then held-out commands
    dq: [0.0872665, 0.1745329]  # the tests: +-5 deg on q1, +-10 deg on q2
    held_out: 40              # random postures, one small command each, never learned from
    sequence: 40              # chained small commands from one posture: x(t) + J dq against the next body
    held_out_step: [0.0349, 0.0873]  # |dq| of both [rad] (2..5 deg)
    body_timeout: 10.0
    grid_timeout: 30.0        # wait for the estimator's latched jacobian_grid [s]

jacobian_estimator:
  grid:                       # n1 x n2 nodes over the arm's joint range (the scene's arm/q_min, q_max; on a
    n1: 11                    # real arm its own limits); the driver's sweep visits the nodes it announces
    n2: 11
  assign_tolerance: 0.001     # a sample belongs to a node when its command starts within this of it [rad]
  min_samples: 3
  max_condition: 1000.0
  online:                     # beyond the paper: Broyden updates from every command off the grid
    enabled: true
    alpha: 0.5
    mode: nearest

feature_extractor:
  contrast_threshold: 0.04
  edge_threshold: 10.0
  n_octave_layers: 3
  sigma: 1.6
  nfeatures: 0
  roi: []

body_detector:
  matching:                   # the default: ratio test + mutual check within a bounded radius, then a guided pass
    strategy: ratio_mutual
    ratio: 0.8
    search_radius_px: 30.0    # a probe moves the hand by at most ~25 px
    guided: true              # unmatched keypoints looked for again where their matched neighbours went
    guided_radius_px: 3.0
    guided_max_distance: 450.0
  compare_matchers:           # measured in the same run, beside the default
    - strategy: plain         # the paper's: nearest descriptor, no check
      search_radius_px: 0.0   # whole frame, as the paper
  mean_shift:
    kernel: flat              # the Gaussian kernel is ~25x slower and merges small motions into the background
    displacement_bandwidth_px: 1.5
    position_bandwidth_px: 50.0
  min_cluster_size: 5
  min_motion_px: 1.0
  motion_gate_px: 0.5         # only matches that moved this much are clustered (0: all, as the paper)
  max_joint_step: 0.2         # larger commands reposition the arm and are not body probes (tests reach 10 deg)

evaluator:
  near_link_px: 15.0          # "around the link"
  match_tolerance_px: 3.0     # a hand match within 3 px of the true position is a success
