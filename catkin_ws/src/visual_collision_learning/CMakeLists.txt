cmake_minimum_required(VERSION 3.10)
project(visual_collision_learning)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  actionlib actionlib_msgs cv_bridge dynamic_reconfigure geometry_msgs image_transport message_generation nodelet pluginlib roscpp
  sensor_msgs std_msgs std_srvs tf2 tf2_msgs tf2_ros visualization_msgs)

find_package(Eigen3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d)
find_package(Bullet REQUIRED)
find_package(VISP REQUIRED COMPONENTS visp_core)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED osmesa)
# After ViSP's config, which resets CMAKE_CXX_STANDARD_REQUIRED.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

add_message_files(FILES
  BodyObservation.msg
  BodyVerdict.msg
  CollisionState.msg
  ExperimentStatus.msg
  FeatureFrame.msg
  FeatureMatches.msg
  GroundTruthState.msg
  ImagePath.msg
  JacobianGrid.msg
  JacobianPrediction.msg
  Keypoint.msg
  LearningSwitch.msg
  MotorCommand.msg
  Obstacle.msg
  StepResult.msg
)
add_service_files(FILES SetObstacles.srv)
add_action_files(FILES Reach.action)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs std_msgs)
# What a researcher tunes live (rqt_reconfigure), validated by the nodelets' own YAML readers (src/nodelets/live_params.h).
generate_dynamic_reconfigure_options(cfg/BodyDetectorLive.cfg cfg/CollisionLearnerLive.cfg cfg/GridPlannerLive.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_common ${PROJECT_NAME}_sim ${PROJECT_NAME}_vision ${PROJECT_NAME}_jacobian
  CATKIN_DEPENDS
    actionlib actionlib_msgs cv_bridge dynamic_reconfigure geometry_msgs image_transport message_runtime nodelet pluginlib roscpp
    sensor_msgs std_msgs std_srvs tf2 tf2_msgs tf2_ros visualization_msgs
  DEPENDS OpenCV
)

include_directories(include ${catkin_INCLUDE_DIRS})
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${BULLET_INCLUDE_DIRS} ${OSMESA_INCLUDE_DIRS}
  ${VISP_INCLUDE_DIRS})

# --- ROS-free core: one library per module folder, each linking only what it needs ---------------
# The learners (vision, jacobian, collision, planning) never link the simulator; the evaluation module
# is the only one that reads ground truth. Adding a file to a module folder needs no edit here.
set(VCL_MODULES common arm_interface sim vision jacobian collision planning experiment evaluation)
set(VCL_common_LINKS ${OpenCV_LIBS})
set(VCL_arm_interface_LINKS common ${OpenCV_LIBS})  # OpenCV: decoding a compressed camera
set(VCL_sim_LINKS common ${OpenCV_LIBS} ${BULLET_LIBRARIES} ${OSMESA_LIBRARIES})
set(VCL_vision_LINKS common ${OpenCV_LIBS})
set(VCL_jacobian_LINKS common ${VISP_LIBRARIES})
set(VCL_collision_LINKS vision jacobian)
set(VCL_planning_LINKS jacobian ${OpenCV_LIBS})  # OpenCV: the debug image
set(VCL_experiment_LINKS jacobian vision sim)  # sim: kinematics to lay out obstacles; never a learner
set(VCL_evaluation_LINKS sim jacobian vision)
set(VCL_CORE_LIBRARIES)
foreach(module ${VCL_MODULES})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS src/${module}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_library(${PROJECT_NAME}_${module} ${sources})
  set(links)
  foreach(dep ${VCL_${module}_LINKS})
    if(TARGET ${PROJECT_NAME}_${dep})
      list(APPEND links ${PROJECT_NAME}_${dep})
    elseif(NOT dep MATCHES "^(common|sim|vision|jacobian|collision|planning|experiment|evaluation)$")
      list(APPEND links ${dep})
    endif()
  endforeach()
  target_link_libraries(${PROJECT_NAME}_${module} ${links})
  list(APPEND VCL_CORE_LIBRARIES ${PROJECT_NAME}_${module})
endforeach()

# --- Thin ROS wrappers -------------------------------------------------------------------------
add_library(${PROJECT_NAME}_nodelets
  src/nodelets/arm_interface_conversions.cpp
  src/nodelets/body_detector_nodelet.cpp
  src/nodelets/body_tracker_nodelet.cpp
  src/nodelets/body_tracking_conversions.cpp
  src/nodelets/collision_conversions.cpp
  src/nodelets/collision_learner_nodelet.cpp
  src/nodelets/collision_params.cpp
  src/nodelets/compressed_image_decoder_nodelet.cpp
  src/nodelets/evaluator_conversions.cpp
  src/nodelets/evaluator_nodelet.cpp
  src/nodelets/experiment_driver_nodelet.cpp
  src/nodelets/feature_conversions.cpp
  src/nodelets/feature_extractor_nodelet.cpp
  src/nodelets/grid_planner_nodelet.cpp
  src/nodelets/heap_trim_nodelet.cpp
  src/nodelets/input_checks.cpp
  src/nodelets/jacobian_conversions.cpp
  src/nodelets/jacobian_estimator_nodelet.cpp
  src/nodelets/learning_switches.cpp
  src/nodelets/param_reader.cpp
  src/nodelets/planner_conversions.cpp
  src/nodelets/position_command_adapter_nodelet.cpp
  src/nodelets/reach_recorder.cpp
  src/nodelets/ros_experiment_ports.cpp
  src/nodelets/ros_reach_port.cpp
  src/nodelets/scene_params.cpp
  src/nodelets/sim_conversions.cpp
  src/nodelets/simulator_nodelet.cpp
)
add_dependencies(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_nodelets ${VCL_CORE_LIBRARIES} ${catkin_LIBRARIES})

set(VCL_INSTALL_TARGETS ${VCL_CORE_LIBRARIES} ${PROJECT_NAME}_nodelets)
list(SORT VCL_INSTALL_TARGETS)
install(TARGETS ${VCL_INSTALL_TARGETS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES test/rostest/test_nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test/rostest)
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS
  scripts/eval.py
  scripts/make_report.py
  scripts/offline_player.py
  scripts/reach.py
  scripts/sim_sweep.py
  scripts/soak.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# --- Tests -------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)

  # One gtest binary per module's test folder, linking that module alone (and gtest).
  set(VCL_TEST_SUPPORT_experiment_LINKS ${PROJECT_NAME}_sim)  # the in-process phase test drives sim::Simulator
  foreach(module ${VCL_MODULES})
    file(GLOB test_sources CONFIGURE_DEPENDS test/${module}/*_test.cpp)
    if(test_sources AND TARGET ${PROJECT_NAME}_${module})
      catkin_add_gtest(${PROJECT_NAME}_${module}_test ${test_sources})
      target_link_libraries(${PROJECT_NAME}_${module}_test ${PROJECT_NAME}_${module} ${VCL_TEST_SUPPORT_${module}_LINKS}
        gtest_main)
    endif()
  endforeach()

  # Message conversions: ROS messages, but no master needed.
  file(GLOB conversion_tests CONFIGURE_DEPENDS test/nodelets/*_test.cpp)
  catkin_add_gtest(${PROJECT_NAME}_conversions_test ${conversion_tests})
  target_link_libraries(${PROJECT_NAME}_conversions_test ${PROJECT_NAME}_nodelets gtest_main)

  # A probe nodelet loaded next to the simulator in the integration tests.
  add_library(${PROJECT_NAME}_test_nodelets test/rostest/zero_copy_probe_nodelet.cpp)
  add_dependencies(${PROJECT_NAME}_test_nodelets ${PROJECT_NAME}_generate_messages_cpp)
  target_link_libraries(${PROJECT_NAME}_test_nodelets ${catkin_LIBRARIES})

  add_rostest(test/rostest/simulator_topics.test)
  add_rostest(test/rostest/simulator_bad_params.test)
  add_rostest(test/rostest/bad_input.test)
  add_rostest(test/rostest/stereo_image_proc.test)
  add_rostest(test/rostest/body_detection.test)
  add_rostest(test/rostest/body_tracking.test)
  add_rostest(test/rostest/jacobian_sweep.test)
  add_rostest(test/rostest/collision_learning.test)
  add_rostest(test/rostest/reach.test)
  add_rostest(test/rostest/feature_burst.test)
  add_rostest(test/rostest/fault_relay.test)
  add_rostest(test/rostest/fault_reload.test)
  add_rostest(test/rostest/rviz_replay.test)
  add_rostest(test/rostest/offline_rerun.test)
  add_rostest(test/rostest/distributed.test)
  add_rostest(test/rostest/live_params.test)
  add_rostest(test/rostest/real_arm.test)
  add_rostest(test/rostest/real_arm.test ARGS compressed:=true results_dir:=/tmp/vcl_real_arm_compressed_test)

  # Unset args: replay.launch and offline.launch need bag:=, the includes their results_dir.
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES IGNORE_UNSET_ARGS)
  roslaunch_add_file_check(launch/include USE_TEST_DEPENDENCIES IGNORE_UNSET_ARGS)
endif()

# --- Benchmarks (make bench) ---------------------------------------------------------------------
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(${PROJECT_NAME}_sim_bench bench/sim_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_sim_bench ${PROJECT_NAME}_sim benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_sim_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  add_executable(${PROJECT_NAME}_vision_bench bench/vision_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_vision_bench ${PROJECT_NAME}_vision benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_vision_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  add_executable(${PROJECT_NAME}_jacobian_bench bench/jacobian_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_jacobian_bench ${PROJECT_NAME}_jacobian benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_jacobian_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  add_executable(${PROJECT_NAME}_collision_bench bench/collision_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_collision_bench ${PROJECT_NAME}_collision benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_collision_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  add_executable(${PROJECT_NAME}_planning_bench bench/planning_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_planning_bench ${PROJECT_NAME}_planning benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_planning_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
