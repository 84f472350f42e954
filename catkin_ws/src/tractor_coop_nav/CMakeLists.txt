cmake_minimum_required(VERSION 3.10)
project(tractor_coop_nav)

find_package(catkin REQUIRED COMPONENTS diagnostic_updater geometry_msgs nav_msgs roscpp tf2_ros tractor_coop_can tractor_coop_core
  tractor_coop_msgs tractor_coop_ros)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS diagnostic_updater geometry_msgs nav_msgs roscpp tf2_ros tractor_coop_can tractor_coop_core tractor_coop_msgs
    tractor_coop_ros
)

# The navigator logic without ROS (tested with a loopback bus, no roscore).
add_library(${PROJECT_NAME} src/EmergencyStopLatch.cpp src/Navigator.cpp src/SpeedSourceSelector.cpp)
target_link_libraries(${PROJECT_NAME} ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)

add_executable(navigator nodes/navigator_node.cpp)
target_link_libraries(navigator ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(navigator ${catkin_EXPORTED_TARGETS})
target_compile_options(navigator PRIVATE -Wall -Wextra -Werror)

install(TARGETS ${PROJECT_NAME} navigator
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test test/closed_loop_can_test.cpp test/emergency_stop_test.cpp test/speed_source_test.cpp)
  target_link_libraries(${PROJECT_NAME}_test ${PROJECT_NAME} gtest_main)
  target_compile_definitions(${PROJECT_NAME}_test PRIVATE TRACTOR_COOP_REPO_DIR="${PROJECT_SOURCE_DIR}/../../..")
  target_compile_options(${PROJECT_NAME}_test PRIVATE -Wall -Wextra -Werror)
  # Separate processes on sim time: ecu_stub + navigator on a loopback bus.
  find_package(rostest REQUIRED)
  add_rostest(test/drive_pass_turn.test)
  add_rostest(test/ecu_timeout.test)
  catkin_install_python(PROGRAMS test/drive_check.py test/ecu_timeout_check.py
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
