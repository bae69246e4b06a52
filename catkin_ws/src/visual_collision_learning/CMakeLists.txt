cmake_minimum_required(VERSION 3.10)
project(visual_collision_learning)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  cv_bridge geometry_msgs image_transport message_generation nodelet pluginlib roscpp sensor_msgs std_msgs tf2
  tf2_msgs tf2_ros visualization_msgs)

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
  ExperimentStatus.msg
  FeatureFrame.msg
  FeatureMatches.msg
  GroundTruthState.msg
  JacobianGrid.msg
  JacobianPrediction.msg
  Keypoint.msg
  MotorCommand.msg
  Obstacle.msg
  StepResult.msg
)
add_service_files(FILES SetObstacles.srv)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS
    cv_bridge geometry_msgs image_transport message_runtime nodelet pluginlib roscpp sensor_msgs std_msgs tf2
    tf2_msgs tf2_ros visualization_msgs
  DEPENDS OpenCV
)

include_directories(include ${catkin_INCLUDE_DIRS})
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${BULLET_INCLUDE_DIRS} ${OSMESA_INCLUDE_DIRS}
  ${VISP_INCLUDE_DIRS})

# --- ROS-free core: one folder per module ------------------------------------------------------
add_library(${PROJECT_NAME}_core
  src/experiment/body_acquisition_plan.cpp
  src/experiment/body_evaluation.cpp
  src/experiment/jacobian_evaluation.cpp
  src/experiment/json.cpp
  src/jacobian/broyden_update.cpp
  src/jacobian/cell_jacobian.cpp
  src/jacobian/damped_inverse.cpp
  src/jacobian/jacobian_cell.cpp
  src/jacobian/jacobian_grid.cpp
  src/jacobian/jacobian_grid_io.cpp
  src/jacobian/jacobian_grid_spec.cpp
  src/jacobian/online_jacobian_grid.cpp
  src/jacobian/test_displacements.cpp
  src/sim/arm_kinematics.cpp
  src/sim/collision_world.cpp
  src/sim/offscreen_renderer.cpp
  src/sim/pinhole_camera.cpp
  src/sim/scene_config.cpp
  src/sim/simulator.cpp
  src/sim/texture_generator.cpp
  src/vision/body_detector.cpp
  src/vision/body_selection.cpp
  src/vision/debug_drawer.cpp
  src/vision/feature_matcher.cpp
  src/vision/feature_set.cpp
  src/vision/mean_shift.cpp
  src/vision/motion_point.cpp
  src/vision/noise_feature_store.cpp
  src/vision/sift_extractor.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${OpenCV_LIBS} ${BULLET_LIBRARIES} ${OSMESA_LIBRARIES} ${VISP_LIBRARIES})

# --- Thin ROS wrappers -------------------------------------------------------------------------
add_library(${PROJECT_NAME}_nodelets
  src/nodelets/body_detector_nodelet.cpp
  src/nodelets/evaluator_nodelet.cpp
  src/nodelets/experiment_driver_nodelet.cpp
  src/nodelets/feature_conversions.cpp
  src/nodelets/feature_extractor_nodelet.cpp
  src/nodelets/jacobian_conversions.cpp
  src/nodelets/jacobian_estimator_nodelet.cpp
  src/nodelets/param_reader.cpp
  src/nodelets/scene_params.cpp
  src/nodelets/simulator_nodelet.cpp
)
add_dependencies(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES test/rostest/test_nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test/rostest)
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS
  scripts/make_report.py
  scripts/sim_sweep.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# --- Tests -------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)

  catkin_add_gtest(${PROJECT_NAME}_sim_test
    test/sim/arm_kinematics_test.cpp
    test/sim/offscreen_renderer_test.cpp
    test/sim/scene_config_test.cpp
    test/sim/simulator_test.cpp)
  target_link_libraries(${PROJECT_NAME}_sim_test ${PROJECT_NAME}_core gtest_main)

  catkin_add_gtest(${PROJECT_NAME}_experiment_test
    test/experiment/body_acquisition_plan_test.cpp
    test/experiment/body_evaluation_test.cpp
    test/experiment/jacobian_evaluation_test.cpp
    test/experiment/json_test.cpp)
  target_link_libraries(${PROJECT_NAME}_experiment_test ${PROJECT_NAME}_core gtest_main)

  catkin_add_gtest(${PROJECT_NAME}_jacobian_test
    test/jacobian/broyden_update_test.cpp
    test/jacobian/cell_jacobian_test.cpp
    test/jacobian/damped_inverse_test.cpp
    test/jacobian/jacobian_grid_io_test.cpp
    test/jacobian/jacobian_grid_spec_test.cpp
    test/jacobian/jacobian_grid_test.cpp
    test/jacobian/online_jacobian_grid_test.cpp
    test/jacobian/test_displacements_test.cpp)
  target_link_libraries(${PROJECT_NAME}_jacobian_test ${PROJECT_NAME}_core gtest_main)

  # Message conversions: ROS messages, but no master needed.
  catkin_add_gtest(${PROJECT_NAME}_conversions_test test/nodelets/feature_conversions_test.cpp)
  target_link_libraries(${PROJECT_NAME}_conversions_test ${PROJECT_NAME}_nodelets gtest_main)

  catkin_add_gtest(${PROJECT_NAME}_vision_test
    test/vision/body_detector_test.cpp
    test/vision/body_selection_test.cpp
    test/vision/command_frame_pairer_test.cpp
    test/vision/debug_drawer_test.cpp
    test/vision/feature_matcher_test.cpp
    test/vision/mean_shift_test.cpp
    test/vision/noise_feature_store_test.cpp
    test/vision/sift_extractor_test.cpp)
  target_link_libraries(${PROJECT_NAME}_vision_test ${PROJECT_NAME}_core gtest_main)

  # A probe nodelet loaded next to the simulator in the integration tests.
  add_library(${PROJECT_NAME}_test_nodelets test/rostest/zero_copy_probe_nodelet.cpp)
  add_dependencies(${PROJECT_NAME}_test_nodelets ${PROJECT_NAME}_generate_messages_cpp)
  target_link_libraries(${PROJECT_NAME}_test_nodelets ${catkin_LIBRARIES})

  add_rostest(test/rostest/simulator_topics.test)
  add_rostest(test/rostest/simulator_bad_params.test)
  add_rostest(test/rostest/stereo_image_proc.test)
  add_rostest(test/rostest/body_detection.test)
  add_rostest(test/rostest/jacobian_sweep.test)

  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
endif()

# --- Benchmarks (make bench) ---------------------------------------------------------------------
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(${PROJECT_NAME}_sim_bench bench/sim_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_sim_bench ${PROJECT_NAME}_core benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_sim_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  add_executable(${PROJECT_NAME}_vision_bench bench/vision_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_vision_bench ${PROJECT_NAME}_core benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_vision_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  add_executable(${PROJECT_NAME}_jacobian_bench bench/jacobian_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_jacobian_bench ${PROJECT_NAME}_core benchmark::benchmark)
  install(TARGETS ${PROJECT_NAME}_jacobian_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
