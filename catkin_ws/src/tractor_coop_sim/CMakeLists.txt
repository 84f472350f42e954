cmake_minimum_required(VERSION 3.10)
project(tractor_coop_sim)

find_package(catkin REQUIRED COMPONENTS roscpp rosgraph_msgs tractor_coop_core tractor_coop_msgs tractor_coop_ros)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS roscpp rosgraph_msgs tractor_coop_core tractor_coop_msgs tractor_coop_ros
)

# Plain C++ (no ROS): the barrier logic, tested without a roscore.
add_library(${PROJECT_NAME} src/LockstepBarrier.cpp)
target_link_libraries(${PROJECT_NAME} ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)

add_executable(sim_clock nodes/sim_clock.cpp)
target_link_libraries(sim_clock ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(sim_clock ${catkin_EXPORTED_TARGETS})
target_compile_options(sim_clock PRIVATE -Wall -Wextra -Werror)

install(TARGETS ${PROJECT_NAME} sim_clock
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_barrier_test test/lockstep_barrier_test.cpp)
  target_link_libraries(${PROJECT_NAME}_barrier_test ${PROJECT_NAME} gtest_main)
  find_package(rostest REQUIRED)
  add_rostest(test/sim_clock.test)
  catkin_install_python(PROGRAMS test/sim_clock_test.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
