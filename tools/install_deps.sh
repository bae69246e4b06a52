#!/bin/bash
# Installs the Debian packages the workspace needs, only those that are missing (a quick no-op when all
# are there). Debian 12 ships ROS 1 in /usr; on Ubuntu 20.04 with /opt/ros/noetic the ROS packages come
# from the ROS apt repository under their ros-noetic-* names.
set -euo pipefail

COMMON="cmake g++ make ccache pkg-config libeigen3-dev libopencv-dev libvisp-dev libbullet-dev libosmesa6-dev
  libgtest-dev libbenchmark-dev xvfb imagemagick python3-matplotlib python3-numpy python3-yaml python3-pil"

if [ -f /opt/ros/noetic/setup.bash ]; then
  ROS="ros-noetic-ros-base ros-noetic-nodelet ros-noetic-pluginlib ros-noetic-image-transport ros-noetic-cv-bridge
    ros-noetic-tf2-ros ros-noetic-dynamic-reconfigure ros-noetic-actionlib ros-noetic-rosbag ros-noetic-rostest ros-noetic-rviz
    ros-noetic-sensor-msgs ros-noetic-visualization-msgs ros-noetic-stereo-msgs ros-noetic-stereo-image-proc
    python3-catkin-lint"
else
  ROS="catkin python3-catkin-pkg catkin-lint ros-core-dev libroscpp-dev libnodeletlib-dev libnodelet-dev
    libnodeletlib-tools pluginlib-dev libimage-transport-dev libcv-bridge-dev libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure libtf2-ros-dev libactionlib-dev
    libactionlib-msgs-dev librosbag-dev python3-rosbag python3-roslib librostest-dev python3-rostest python3-roslaunch
    python3-rosmaster python3-rosnode python3-rostopic python3-rosunit python3-rosparam rospack-tools rosout rviz
    ros-message-generation ros-message-runtime libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev
    libvisualization-msgs-dev libtf2-msgs-dev libstd-srvs-dev libstereo-msgs-dev ros-stereo-image-proc
    libstereo-image-proc-dev python3-sensor-msgs python3-visualization-msgs python3-geometry-msgs
    python3-std-msgs python3-std-srvs python3-actionlib python3-actionlib-msgs python3-stereo-msgs python3-nodelet python3-rosgraph-msgs rosbash"
fi

missing=()
for p in $COMMON $ROS; do
  if [ "$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null)" != "installed" ]; then missing+=("$p"); fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install_deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
