# The planner's path in the left image (planner/path): the body positions of the current or last reach goal.
Header header                # stamp of the last position; frame of the left camera's optical frame
geometry_msgs/Point target   # pixels, z = 0
geometry_msgs/Point[] points # body positions, pixels, the start first
bool done                    # the goal has ended
bool success
