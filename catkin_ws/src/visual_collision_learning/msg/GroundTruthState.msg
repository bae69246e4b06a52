# Simulator ground truth after one command. For evaluation only: learning nodelets never read it.
Header header                  # the same stamp as the images of this step; frame world
uint32 id                      # the command's id
bool blocked                   # the commanded motion hit an obstacle
bool stopped_at_contact        # with stop_at_contact, the arm moved up to the contact
geometry_msgs/Point contact_point   # world frame, valid when blocked
string contact_link            # link1 or link2, empty when not blocked
string contact_obstacle        # obstacle name, empty when not blocked
float64[] q                    # radians, posture after the command
string[] obstacle_names        # every obstacle of the scene, in order
float64[] obstacle_distances   # [m] least distance between the arm and each obstacle at q (< 0: penetrating)
geometry_msgs/Pose link1_pose  # world frame, origin at joint 1, x along the link
geometry_msgs/Pose link2_pose  # world frame, origin at joint 2
geometry_msgs/Pose tool_pose   # world frame, link 2's tip
geometry_msgs/Pose left_camera_pose   # stereo_left_optical in world
geometry_msgs/Pose right_camera_pose  # stereo_right_optical in world
