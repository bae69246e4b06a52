# A real arm's joint limits [rad], in joint_names order (launch/real_arm.launch). Read by the position command
# adapter (~arm: every target is clamped to them), the experiment driver (~scene/arm: the phases lay out their
# postures in them) and the Jacobian estimator (~scene/arm: its grid spans them). Nothing else of a scene is needed
# on a real arm. Set them a little inside the arm's own limits: the controller must reach every posture between.
# These are the simulated arm's (config/scenes/default.yaml), which test/rostest/real_arm.test drives.
arm:
  q_min: [0.0, 0.8726646]          # 0 deg, 50 deg
  q_max: [0.8726646, 2.6179939]    # 50 deg, 150 deg
