# Two obstacles at once: a box of the scene's own stands in view but out of the arm's reach throughout (it must never
# be mistaken for a collision), while the driver's test box is larger, lower, turned 20 deg from link 2 and at other
# places A and B. Otherwise as default.yaml. Units: metres and radians (REP 103).
arm:
  link_length: [0.30, 0.25]
  link_width: [0.06, 0.05]
  link_thickness: [0.03, 0.03]
  q_min: [0.0, 0.8726646]          # 0 deg, 50 deg
  q_max: [0.8726646, 2.6179939]    # 50 deg, 150 deg
  q_start: [0.4363323, 1.7453293]  # 25 deg, 100 deg
  base_size: 0.09
camera:
  width: 640
  height: 480
  fx: 600.0
  fy: 600.0
  cx: 319.5
  cy: 239.5
  position: [0.12, 0.17, 0.85]     # above the arm, looking straight down
  look_at: [0.12, 0.17, 0.0]
  up: [0.0, 1.0, 0.0]              # world +y appears up in the image, +x to the right
  baseline: 0.10
  near_clip: 0.05
  far_clip: 5.0
background:
  size_x: 1.6
  size_y: 1.2
  center_x: 0.12
  center_y: 0.17
  z: -0.06
obstacles:                         # the scene's own boxes; they stay while the driver places its test box
  - name: bystander
    position: [-0.24, 0.42, 0.01]  # box centre, world frame: 0.47 m from the nearest link-1 tip, out of reach
    yaw: 0.4
    size: [0.10, 0.07, 0.14]
test_box:                          # the box the experiment driver stands beside link 2 (collision learning, avoidance)
  size: [0.11, 0.07, 0.10]         # along link 2, across it, height [m]
  yaw: 0.35                        # about z from link 2's direction at the touch posture [rad]
  place_a: [0.30, 0.30]            # the posture where link 2 touches it while learning, fractions of each joint's range
  place_b: [0.85, 0.45]            # never seen while learning (the default scene's: the reach demo stays clear of it)
  along: 0.7                       # its centre at 70 % of link 2's length
  gap: 0.005                       # [m] between link 2 and its nearest point at the touch posture
textures:
  arm: confetti                    # confetti: dense marks (~160 SIFT keypoints on link 2); sparse: ~30, a real arm's
  obstacles: own                   # own: warm colours; like_arm: link 2's palette and marks
simulation:
  max_substep: 0.0087266           # 0.5 deg between collision checks
  stop_at_contact: true            # a real arm stops at the contact (the next push then leaves it there, Eq. 6);
                                   # false: a blocked command leaves the arm where it was
  pixel_noise_stddev: 0.0
  noise_seed: 1
  texture_seed: 17
  texels_per_metre: 1500.0
