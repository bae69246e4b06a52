# The arm's answer to one MotorCommand: what a real arm's driver can report. It names no obstacle and no
# link (contact is ground truth, under ground_truth/ alone); no learner decides anything from `reason`.
Header header
uint32 id          # the command's id
bool accepted      # false: the command was refused (NaN, wrong number of joints, unknown mode) and nothing moved
bool clamped       # the target was clamped to the joint limits
string reason      # for people: why refused, or what was clamped
float64[] q_before # joint readings before the command [rad]
float64[] q_after  # joint readings after it [rad]
float64[] dq_commanded  # radians: the displacement asked for, after clamping to the joint limits
