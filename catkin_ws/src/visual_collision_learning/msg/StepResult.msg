# The simulator's (or a real arm driver's) answer to one MotorCommand.
Header header
uint32 id          # the command's id
bool accepted      # false: the command was refused (see reason) and nothing moved
string reason      # why refused, or what was changed (clamped, blocked, stopped at contact)
float64[] q_before # radians
float64[] q_after  # radians
float64[] dq_commanded  # radians: the displacement asked for, after clamping to the joint limits
