# A box obstacle in the world frame.
string name
geometry_msgs/Pose pose        # box centre and orientation, world frame
geometry_msgs/Vector3 size     # box edge lengths, metres
