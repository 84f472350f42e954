cmake_minimum_required(VERSION 3.10)
project(tractor_coop_viz)

find_package(catkin REQUIRED COMPONENTS
  roscpp tractor_coop_core tractor_coop_msgs tractor_coop_ros std_msgs geometry_msgs nav_msgs
  visualization_msgs tf2 tf2_ros rviz urdf)
find_package(Qt5 REQUIRED COMPONENTS Widgets)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OGRE REQUIRED IMPORTED_TARGET OGRE)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS roscpp tractor_coop_core tractor_coop_msgs tractor_coop_ros std_msgs geometry_msgs nav_msgs
    visualization_msgs tf2 tf2_ros
)

# Marker building and the markers node's class: plain functions on ROS message types.
add_library(${PROJECT_NAME} src/CoopMarkers.cpp src/Markers.cpp)
target_include_directories(${PROJECT_NAME} PUBLIC include)
target_link_libraries(${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME} ${catkin_EXPORTED_TARGETS})
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)

add_executable(coop_markers src/coop_markers_node.cpp)
target_link_libraries(coop_markers ${PROJECT_NAME})
target_compile_options(coop_markers PRIVATE -Wall -Wextra -Werror)

# Offscreen snapshot tool on librviz (Qt5, OGRE through rviz's include dirs).
add_executable(coop_snapshot src/coop_snapshot.cpp)
target_include_directories(coop_snapshot SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(coop_snapshot ${catkin_LIBRARIES} Qt5::Widgets PkgConfig::OGRE)
add_dependencies(coop_snapshot ${catkin_EXPORTED_TARGETS})
target_compile_options(coop_snapshot PRIVATE -Wall -Wextra -Werror)

install(TARGETS ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS coop_markers coop_snapshot RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
catkin_install_python(PROGRAMS scripts/check_snapshot.py scripts/make_urdf.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Marker building, no ROS master.
  catkin_add_gtest(${PROJECT_NAME}_markers_test test/markers_test.cpp)
  target_link_libraries(${PROJECT_NAME}_markers_test ${PROJECT_NAME} gtest_main)
  target_compile_options(${PROJECT_NAME}_markers_test PRIVATE -Wall -Wextra -Werror)
  # The shipped URDFs: check_urdf, regenerated text equals the checked-in files, dimensions from the config.
  catkin_add_gtest(${PROJECT_NAME}_urdf_test test/urdf_test.cpp)
  find_package(yaml-cpp REQUIRED)  # the test reads the tractor configs itself
  target_link_libraries(${PROJECT_NAME}_urdf_test ${catkin_LIBRARIES} yaml-cpp gtest_main)
  target_compile_definitions(${PROJECT_NAME}_urdf_test PRIVATE TRACTOR_COOP_REPO_DIR="${PROJECT_SOURCE_DIR}/../../.."
    TRACTOR_COOP_MAKE_URDF="${PROJECT_SOURCE_DIR}/scripts/make_urdf.py")
  target_compile_options(${PROJECT_NAME}_urdf_test PRIVATE -Wall -Wextra -Werror)
  # tf tree and markers of the running simulation (sim_pair.launch: robot_state_publisher x2, navigators, coop_markers).
  add_rostest_gtest(${PROJECT_NAME}_ros_test test/viz_ros.test test/viz_ros_test.cpp)
  target_link_libraries(${PROJECT_NAME}_ros_test ${PROJECT_NAME})
  target_compile_options(${PROJECT_NAME}_ros_test PRIVATE -Wall -Wextra -Werror)
  # Offscreen rviz snapshots of the running simulation (short job), mid-turn and at a sim time, checked by colour.
  add_rostest(test/snapshot.test DEPENDENCIES coop_snapshot coop_markers)
endif()
