# One box obstacle in the reach of link 2 (the paper's obstacle, place A). Otherwise as default.yaml.
# Loaded into the Simulator nodelet's private namespace; an unknown key is refused at load.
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
obstacles:
  - name: box_a
    position: [0.02, 0.40, 0.04]   # box centre, world frame
    yaw: 0.0
    size: [0.08, 0.08, 0.16]
simulation:
  max_substep: 0.0087266           # 0.5 deg between collision checks
  stop_at_contact: false           # false: a blocked command leaves the arm where it was (paper Eq. 6)
  pixel_noise_stddev: 0.0
  noise_seed: 1
  texture_seed: 7
  texels_per_metre: 1500.0
