cmake_minimum_required(VERSION 3.10)
project(visual_collision_learning)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

set(CATKIN_DEPS
  roscpp nodelet pluginlib std_msgs geometry_msgs sensor_msgs visualization_msgs
  image_transport cv_bridge tf2 tf2_ros tf2_msgs)
find_package(catkin REQUIRED COMPONENTS ${CATKIN_DEPS} message_generation)

find_package(Eigen3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d)
find_package(Bullet REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED osmesa)

add_message_files(FILES
  MotorCommand.msg
  StepResult.msg
  Obstacle.msg
  GroundTruthState.msg
)
add_service_files(FILES SetObstacles.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS ${CATKIN_DEPS} message_runtime
  DEPENDS OpenCV
)

include_directories(include ${catkin_INCLUDE_DIRS})
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${BULLET_INCLUDE_DIRS} ${OSMESA_INCLUDE_DIRS})

# --- ROS-free core: one folder per module ------------------------------------------------------
add_library(${PROJECT_NAME}_core
  src/sim/scene_config.cpp
  src/sim/arm_kinematics.cpp
  src/sim/pinhole_camera.cpp
  src/sim/collision_world.cpp
  src/sim/texture_generator.cpp
  src/sim/offscreen_renderer.cpp
  src/sim/simulator.cpp
  # vision module (issue 3) sources go here
)
target_link_libraries(${PROJECT_NAME}_core ${OpenCV_LIBS} ${BULLET_LIBRARIES} ${OSMESA_LIBRARIES})

# --- Thin ROS wrappers -------------------------------------------------------------------------
add_library(${PROJECT_NAME}_nodelets
  src/nodelets/simulator_nodelet.cpp
  src/nodelets/param_reader.cpp
  src/nodelets/scene_params.cpp
)
add_dependencies(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS
  scripts/sim_sweep.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# --- Tests -------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)

  catkin_add_gtest(${PROJECT_NAME}_sim_test
    test/sim/arm_kinematics_test.cpp
    test/sim/simulator_test.cpp
    test/sim/offscreen_renderer_test.cpp
    test/sim/scene_config_test.cpp)
  target_link_libraries(${PROJECT_NAME}_sim_test ${PROJECT_NAME}_core)

  # vision module (issue 3) gtests go here

  # A probe nodelet loaded next to the simulator in the integration tests.
  add_library(${PROJECT_NAME}_test_nodelets test/rostest/zero_copy_probe_nodelet.cpp)
  add_dependencies(${PROJECT_NAME}_test_nodelets ${PROJECT_NAME}_generate_messages_cpp)
  target_link_libraries(${PROJECT_NAME}_test_nodelets ${catkin_LIBRARIES})

  add_rostest(test/rostest/simulator_topics.test)
  add_rostest(test/rostest/simulator_bad_params.test)
  add_rostest(test/rostest/stereo_image_proc.test)

  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
endif()

# --- Benchmarks (make bench) ---------------------------------------------------------------------
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(${PROJECT_NAME}_sim_bench bench/sim_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_sim_bench ${PROJECT_NAME}_core benchmark::benchmark)
  # vision module (issue 3) benchmarks go here
endif()
