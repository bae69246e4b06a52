<?xml version="1.0"?>
<package format="3">
  <name>visual_collision_learning</name>
  <version>0.1.0</version>
  <description>
    A 2-link arm with unknown kinematics learns from its own stereo camera where its body is,
    how its commands move it, what a collision looks like and how to reach around an obstacle
    (SIFT body detection, image-Jacobian grid, switched transition models, value iteration).
    Ships a Bullet + OSMesa stereo simulator to learn from.
  </description>
  <maintainer email="vcl@example.org">visual_collision_learning developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>eigen</depend>
  <depend>visp</depend>
  <depend>bullet</depend>
  <depend>libopencv-dev</depend>
  <depend>libosmesa6-dev</depend>

  <exec_depend>rviz</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>roslib</exec_depend>

  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-pil</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>stereo_image_proc</test_depend>
  <test_depend>stereo_msgs</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <!-- built only with tests: a probe used by test/rostest/simulator_topics.test -->
    <nodelet plugin="${prefix}/test/rostest/test_nodelet_plugins.xml"/>
  </export>
</package>
