# The experiment: phases run in order by the ExperimentDriver (launch/experiment.launch phases:= picks).
# The body the learners follow is one launch argument, body:= (tracked by default), for all who need it.
# Units: radians, seconds, pixels.
experiment_driver:
  seed: 1                     # every random draw of the run follows from it; written to metrics.json
  step_timeout: 10.0
  # The open-loop phases (body acquisition, the Jacobian sweep, the collision test sets) send their next command
  # before the learners answer the last, at most this many unobserved: the simulator, both SIFT workers and the
  # learners then work at once. 1: wait for each, as the closed-loop ones (learning at the box, reaching) always do.
  commands_in_flight: 4
  body_acquisition:           # paper Sec. 4.2: P random postures, one small random command at each
    poses: 116
    min_step: 0.0349          # 2 deg
    max_step: 0.0873          # 5 deg
    body_timeout: 10.0
  jacobian_learning:          # paper Sec. 4.2: four tests at each node of the estimator's grid, then held-out commands
    dq: [0.0872665, 0.1745329]  # the tests: +-5 deg on q1, +-10 deg on q2
    chained: true             # the tests as a tour of the grid, each ending on the next node (false: a move before each)
    held_out: 40              # random postures, one small command each, never learned from
    sequence: 40              # chained small commands from one posture: x(t) + J dq against the next body
    held_out_step: [0.0349, 0.0873]  # |dq| of both [rad] (2..5 deg)
    body_timeout: 10.0
    grid_timeout: 30.0        # wait for the estimator's latched jacobian_grid [s]
  collision_learning:         # paper Sec. 3.3, 4.3, Table 1: a box beside link 2 at A (learning and test), then at B;
                              # the box, A and B are the scene's (its test_box section): nothing here depends on it
    episodes: 30              # learning approaches
    back_off: [0.035, 0.175]  # an approach starts 2..10 deg back in q2 from the touch posture [rad]
    spread: 0.08              # and within +-4.6 deg of it in q1 [rad]
    push: [0.035, 0.07]       # each push: 2..4 deg towards the box in q2 [rad]
    push_q1: 0.017            # and up to +-1 deg in q1 [rad]
    max_pushes: 8
    test_images: 294          # per place, as Table 1
    test_approaches: 21       # approaches that end in contact (Table 1 had 21 collision images)
    near: [0.07, 0.26]        # the other test postures: 4..15 deg back in q2 from the touch posture [rad]
    timeout: 10.0             # wait for collision_state [s]
  reaching:                   # paper Sec. 3.4, 4.4, Fig. 9: the planner's reach action, obstacle-free; the demo first
    # The demo (the planner and the evaluator take a phase's first goal as its demo). Postures as fractions of each
    # joint's range: start (40, 85) deg, just backed off from place B's touch posture (42.5, 95) deg; target (5, 135)
    # deg, arm folded. Chosen with avoidance in mind (the same postures there): with the box at place B in the
    # default scene their straight joint path runs through the box for 0.28 of its 1.07 rad, both stay >= 3.5 cm
    # clear of it, and the target stays reachable round it (the free side, q1 < ~12 deg); in the image a body point
    # on link 2 going straight down meets the box on its left, so the planner has to go round on the right.
    demo_start: [0.8, 0.35]
    demo_target: [0.1, 0.85]
    trials: 30                # seeded random trials after the demo
    margin: 0.1               # trial postures keep 10 % of each joint's range from its limits: inside the planner's grid
    min_separation: 0.35      # a trial's start and target at least 20 deg apart (joint-space norm) [rad]
    max_steps: 0              # commands per goal at most; 0: the planner's default (its reach/max_steps)
    goal_timeout: 600.0       # wait for one goal's end [s]: max_steps commands, each imaged and tracked
    body_timeout: 10.0        # wait for the tracked body at a target posture [s]
  avoidance:                  # paper Sec. 4.4, Fig. 10: the same, around a box beside link 2
    demo_start: [0.8, 0.35]   # reaching's demo postures, so that Figures 9 and 10 compare (see reaching above)
    demo_target: [0.1, 0.85]
    trials: 30                # seeded random trials whose straight joint path crosses the box
    margin: 0.1               # as reaching's
    min_separation: 0.35      # [rad], as reaching's
    max_steps: 0              # 0: the planner's default
    goal_timeout: 600.0       # [s]
    body_timeout: 10.0        # [s]
                              # the box: the scene's test box at its place B, as in collision_learning's test at B
    clearance: 0.01           # a trial's start and target at least this far from the box [m]
    path_clearance: 0.002     # the way round: joint-grid cells at least this far from the box are free [m]
    line_step: 0.01           # the straight joint path is checked for the box every 0.01 rad (0.6 deg)
    min_crossing: 0.1         # and runs through it for 0.1 rad (5.7 deg) at least: a graze is nothing to go round
    grid_step: 0.02           # the way round is searched on a joint grid of 0.02 rad (1.1 deg)

jacobian_estimator:
  grid:                       # n1 x n2 nodes over the arm's joint range (the scene's arm/q_min, q_max; on a
    n1: 11                    # real arm its own limits); the driver's sweep visits the nodes it announces
    n2: 11
  assign_tolerance: 0.001     # a sample belongs to a node when its command starts within this of it [rad]
  min_samples: 3
  max_condition: 1000.0
  max_joint_step: 0.2         # larger commands reposition the arm and are no samples [rad]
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
  image_scale: 1.0            # SIFT on the image resized by this, in (0, 1]; 0.5: ~1/4 of the time (OpenCV doubles the
                              # input first) and drops the smallest keypoints; keypoints stay in full-res pixels
  workers: 2                  # frames SIFTed at once, each on its own thread (0: all cores); published in order
  max_pending: 0              # frames the workers hold (queued, running, waiting for an earlier one); a frame beyond
                              # waits in the image queue (10), none is dropped; 0: 2 * workers + 2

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
  compare_in_phases: [body_acquisition]  # they are scored on its probes (body_extraction.by_matcher); in the other
                              # phases they would only take the cores from SIFT. []: compare in every phase
  mean_shift:
    kernel: flat              # the Gaussian kernel is ~25x slower and merges small motions into the background
    displacement_bandwidth_px: 1.5
    position_bandwidth_px: 50.0
  min_cluster_size: 5
  min_motion_px: 1.0
  motion_gate_px: 0.5         # only matches that moved this much are clustered (0: all, as the paper)
  max_joint_step: 0.2         # larger commands reposition the arm and are not body probes (tests reach 10 deg)
  noise_store:                # the unmatched keypoints kept for the collision learner's filter, bounded
    max_entries: 20000        # ~10 MB on disk; beyond it a seeded uniform sample of all offered is kept
    dedup_px: 2.0             # the same descriptor (within dedup_distance) within 2 px is kept once
    dedup_distance: 150.0

body_tracker:                 # beyond the paper (its Sec. 4.5 failure 1): one part of the arm, found in every frame
  learn_phase: body_acquisition   # the model is built from that phase's body clusters when it ends
  stamp_tolerance: 0.0        # [s] between a step and its image
  learner:
    min_frames: 10            # body observations on one part needed for a model
    min_alignment_inliers: 6  # a body cluster joins the part when this many of its features agree with it
    min_support: 2            # features seen on the part only once are dropped
    max_entries: 2000
  localization:
    ratio: 0.8                # Lowe's ratio, model to frame
    max_descriptor_distance: 300.0
    vote_radius_px: 15.0      # votes for the reference point within this agree (SIFT orientations: ~10 deg)
    vote_angle_deg: 30.0
    inlier_px: 3.0            # after the similarity fit, a feature within this of its place agrees
    min_votes: 4
    max_scale_change: 1.3

collision_learner:            # paper Sec. 3.3: switched state-transition models, collision-relevant features
  learning: false             # the driver switches it on for learning and off for the test sets
  max_joint_step: 0.2         # larger commands reposition the arm: no transition is assessed [rad]
  stamp_tolerance: 0.0        # [s] between a step and its image (a camera's latency on a real arm)
  recognizers: [geometric, consistent, paper]   # the first is the default (the planner's); all run on every image
  emerged_since_last_move: false     # true: a push that cannot move is compared with the frame before the last move
  emerged_every_step: false   # true: every step's frames compared for emerged features (their count, the debug
                              # image); false: only where they are memorised, off the closed loop's path (~10 ms)
  switcher:
    sigma_px: 3.0             # scale of the prediction errors in the responsibilities
    account_threshold_px: 6.0 # a model accounts for a transition within this error; else one is created
    max_models: 2             # Eq. 5 and Eq. 6, the paper's setting
  blocked:                    # from vision alone: |J dq| should have been visible and the body did not move
    min_expected_motion_px: 4.0
    max_still_fraction: 0.25
    still_px: 1.5
  local_motion:               # the body's motion from the matches around x(t) when no moving cluster is found
    radius_px: 25.0
    min_matches: 3
    veto_min_matches: 3
    veto_fraction: 0.3
  filter:                     # emerged features kept for the memory
    noise_distance: 150.0     # dropped when this close to a noise feature (the paper's filter, Fig. 4(b))
    spatial_gate: true        # and kept only near the body, where a contact happens
    near_body_px: 80.0
    min_size_px: 0.0
    body_distance: 150.0      # and dropped when this close to a feature seen on the freely moving body (ours)
  geometric:                  # ours: where the body is relative to the obstacle, from depth (see the README)
    table_stride_px: 8        # learning: the table plane from every 8th pixel's depth,
    table_tolerance_m: 0.01   # its inliers within 1 cm
    min_height_m: 0.01        # an obstacle feature stands this far above the table [m]
    static_px: 1.5            # and stays at its pixel (within 1.5 px, descriptor within static_distance)
    static_distance: 200.0
    static_fraction: 0.8      # in 80 % of a learning session's frames from its first contact on
    cluster_link_m: 0.03      # the obstacle: the connected group of those features nearest the contact locus,
    min_features: 4           # of 4 or more
    min_frames: 10            # a shorter learning session keeps the geometry learnt before
    body_depth_radius_px: 2   # the body point's depth: the median within 2 px
    match_distance: 300.0     # recognition: the obstacle's features matched above the table (Lowe ratio)
    ratio: 0.8
    ransac_iterations: 300    # its pose by RANSAC: inliers within 5 mm, at least 4, upright within 15 deg
    inlier_m: 0.005
    min_inliers: 4
    max_tilt_deg: 15.0
    contact_distance_m: 0.012 # a collision when the body is within 12 mm of where pushes were blocked
  scene_memory:               # ours: drop emerged features already seen at their place in a frame the arm left freely
    enabled: false            # (measured with emerged_since_last_move: see the README)
    seen_px: 3.0
    distance: 150.0
    per_place: 6              # features kept per 3 x 3 px place (the newest): < 30 MB for 640 x 480
  memory:
    dedup_distance: 100.0
    dedup_px: 3.0
    max_entries: 2000
  paper:                      # the paper's recogniser: enough keypoints matching the memory
    match_distance: 200.0
    ratio: 0.8
    min_matches: 3
  consistent:                 # ours: the same matches, near the body and at a consistent scale
    match_distance: 200.0
    ratio: 0.8
    near_body_px: 80.0
    max_size_ratio: 1.6
    min_matches: 3

evaluator:
  near_link_px: 15.0          # "around the link"
  match_tolerance_px: 3.0     # a hand match within 3 px of the true position is a success: Table 2's headline
                              # (the old reference; the evaluator's own, though it equals body_detector's
                              # guided_radius_px: nothing ties the two)
  match_tolerances_px: [1.0, 2.0, 3.0]   # Table 2 again at each (sift_matching.at_px), each in (0, 50) px
  contact_distance: 0.01      # [m] an image shows a collision when the arm is this close to an obstacle

planner:                      # the GridPlanner nodelet, paper Sec. 3.4: value iteration on an image grid, the reach action
  grid:
    m1: 10                    # columns (along x) and rows of the image grid
    m2: 10
    extent: []                # [x_min, x_max, y_min, y_max] px; []: the extent of the body positions seen while learning
    margin_px: 0.0            # widens that extent on every side [px]
    min_positions: 20         # body positions seen before a grid over them is made
    learn_phase: jacobian_learning  # the grid is made (and saved) when this phase ends; "": at the first goal
  value_iteration:
    gamma: 0.9
    tolerance: 1.0e-9
    max_iterations: 100000
  reach:
    goal_threshold_px: 0.0    # reached within this of the target [px]; 0: half the smaller cell side
    max_steps: 200            # a goal's default (its max_steps: 0)
    max_misses: 3             # a transition that took the body to a no better cell this often, or that many stalls
                              # in a row, is switched too (in the target's cell the stalls end the goal)
    still_px: 1.5             # a command that moved the body less than this stalled [px]; with no collision
                              # learner, vision alone calls it blocked
  controller:
    damping: 5.0              # of J's inverse [px/rad]
    max_joint_step: 0.19      # a larger step is scaled down to this on its largest joint [rad]: one cell per command
                              # mostly, yet under the learners' 0.2 (larger is repositioning, never assessed)
  step_timeout: 10.0          # wait for arm/step and body/tracked of a command [s]
  collision_timeout: 2.0      # wait for collision_state [s]; with no collision learner, vision alone says blocked
