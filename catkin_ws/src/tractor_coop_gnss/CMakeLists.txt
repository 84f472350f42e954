cmake_minimum_required(VERSION 3.10)
project(tractor_coop_gnss)

find_package(catkin REQUIRED COMPONENTS diagnostic_updater geometry_msgs roscpp sensor_msgs std_msgs
  tractor_coop_core tractor_coop_ros)
find_package(Eigen3 REQUIRED)
# Debian's libgeographiclib-dev ships no CMake package config; find it directly.
find_path(GeographicLib_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
find_library(GeographicLib_LIBRARY NAMES GeographicLib Geographic REQUIRED)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${GeographicLib_INCLUDE_DIR})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS diagnostic_updater geometry_msgs roscpp sensor_msgs std_msgs tractor_coop_core tractor_coop_ros
  DEPENDS EIGEN3
)

# The conversion without ROS (gtest without a roscore); links only the core and GeographicLib.
add_library(${PROJECT_NAME} src/GnssPoseConverter.cpp src/SimulatedReceiver.cpp)
# yaml-cpp directly: the core's YamlReader is used here, and an overlay workspace sees the core only
# through its catkin export, which does not carry the core's own link dependencies.
target_link_libraries(${PROJECT_NAME} ${catkin_LIBRARIES} ${GeographicLib_LIBRARY} Eigen3::Eigen yaml-cpp)
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)

add_executable(gnss_input nodes/gnss_input_node.cpp)
target_link_libraries(gnss_input ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(gnss_input ${catkin_EXPORTED_TARGETS})
target_compile_options(gnss_input PRIVATE -Wall -Wextra -Werror)

# The simulated receiver and IMU (simulation only: the stub ECU's pose as NavSatFix + Imu).
add_executable(gnss_sim nodes/gnss_sim_node.cpp)
target_link_libraries(gnss_sim ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(gnss_sim ${catkin_EXPORTED_TARGETS})
target_compile_options(gnss_sim PRIVATE -Wall -Wextra -Werror)

install(TARGETS gnss_input gnss_sim ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The repo root, symlinks resolved (workspaces often link the package dirs into their src/).
  get_filename_component(package_dir "${PROJECT_SOURCE_DIR}" REALPATH)
  get_filename_component(TRACTOR_COOP_REPO_DIR "${package_dir}/../../.." ABSOLUTE)
  catkin_add_gtest(${PROJECT_NAME}_test test/gnss_pose_converter_test.cpp)
  target_link_libraries(${PROJECT_NAME}_test ${PROJECT_NAME} gtest_main)
  target_compile_definitions(${PROJECT_NAME}_test PRIVATE TRACTOR_COOP_REPO_DIR="${TRACTOR_COOP_REPO_DIR}")
  target_compile_options(${PROJECT_NAME}_test PRIVATE -Wall -Wextra -Werror)
  # The node with a played receiver and IMU (pose, degradation, recovery, diagnostics).
  find_package(rostest REQUIRED)
  add_rostest(test/gnss_input.test DEPENDENCIES gnss_input)
  # gnss_sim and gnss_input as lock-step participants of the real sim clock (the chain's ordering);
  # the checker plays the ECU in C++ (one poll thread, as the navigator sees the topics).
  find_package(tractor_coop_msgs REQUIRED)
  add_rostest_gtest(gnss_lockstep_check test/gnss_lockstep.test test/gnss_lockstep_check.cpp)
  target_include_directories(gnss_lockstep_check SYSTEM PRIVATE ${tractor_coop_msgs_INCLUDE_DIRS})
  target_link_libraries(gnss_lockstep_check ${PROJECT_NAME} ${catkin_LIBRARIES})
  add_dependencies(gnss_lockstep_check gnss_input gnss_sim ${catkin_EXPORTED_TARGETS})
  target_compile_options(gnss_lockstep_check PRIVATE -Wall -Wextra -Werror)

  # The table-driven bad-configuration test (test/config_validation_test.cpp): a plain gtest
  # executable, not a catkin test; test/config_validation_test.sh runs it together with the
  # navigator start-up checks. Built here because it needs the core, this package and the link.
  find_package(GTest REQUIRED)
  find_package(tractor_coop_link REQUIRED)
  add_executable(config_validation_test test/config_validation_test.cpp)
  target_include_directories(config_validation_test SYSTEM PRIVATE ${tractor_coop_link_INCLUDE_DIRS})
  target_link_libraries(config_validation_test ${PROJECT_NAME} ${tractor_coop_link_LIBRARIES} ${catkin_LIBRARIES}
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(config_validation_test PRIVATE TRACTOR_COOP_REPO_DIR="${TRACTOR_COOP_REPO_DIR}")
  target_compile_options(config_validation_test PRIVATE -Wall -Wextra -Werror)
endif()
