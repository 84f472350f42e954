cmake_minimum_required(VERSION 3.10)
project(tractor_coop_sim)

find_package(catkin REQUIRED COMPONENTS geometry_msgs roscpp rosgraph_msgs std_msgs tractor_coop_core tractor_coop_msgs tractor_coop_ros)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS geometry_msgs roscpp rosgraph_msgs std_msgs tractor_coop_core tractor_coop_msgs tractor_coop_ros
)

# Plain C++ (no ROS): the barrier logic, tested without a roscore.
add_library(${PROJECT_NAME} src/LockstepBarrier.cpp)
target_link_libraries(${PROJECT_NAME} ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)

add_executable(sim_clock nodes/sim_clock.cpp)
target_link_libraries(sim_clock ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(sim_clock ${catkin_EXPORTED_TARGETS})
target_compile_options(sim_clock PRIVATE -Wall -Wextra -Werror)

# The metrics recorder of the simulated field job (core RunRecorder on the ROS graph).
add_executable(metrics_recorder nodes/metrics_recorder.cpp)
target_link_libraries(metrics_recorder ${catkin_LIBRARIES})
add_dependencies(metrics_recorder ${catkin_EXPORTED_TARGETS})
target_compile_options(metrics_recorder PRIVATE -Wall -Wextra -Werror)

# Launch-time helper: scenario check and start poses for the stub ECUs.
add_executable(tractor_coop_job nodes/job_tool.cpp)
target_link_libraries(tractor_coop_job ${catkin_LIBRARIES})
add_dependencies(tractor_coop_job ${catkin_EXPORTED_TARGETS})
target_compile_options(tractor_coop_job PRIVATE -Wall -Wextra -Werror)

install(TARGETS metrics_recorder sim_clock tractor_coop_job ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_barrier_test test/lockstep_barrier_test.cpp)
  target_link_libraries(${PROJECT_NAME}_barrier_test ${PROJECT_NAME} gtest_main)
  find_package(rostest REQUIRED)
  add_rostest(test/sim_clock.test)
  # The graph against the batch simulator: test/sim_agreement_test.sh (a system test of scripts/test).
  catkin_install_python(PROGRAMS test/sim_clock_test.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
