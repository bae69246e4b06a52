# A motor command for the arm. Joint order follows joint_states (joint1, joint2).
uint8 RELATIVE=0
uint8 ABSOLUTE=1
Header header
uint32 id
uint8 mode
float64[] q        # radians: a displacement for RELATIVE, a posture for ABSOLUTE
