cmake_minimum_required(VERSION 3.10)
project(tractor_coop_ros)

find_package(catkin REQUIRED COMPONENTS roscpp tractor_coop_core tractor_coop_msgs geometry_msgs nav_msgs)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS roscpp tractor_coop_core tractor_coop_msgs geometry_msgs nav_msgs
)

add_library(${PROJECT_NAME} src/Conversions.cpp src/Job.cpp src/LockstepCycle.cpp src/LockstepInputs.cpp src/Params.cpp
            src/SimAcknowledger.cpp)
target_link_libraries(${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME} ${catkin_EXPORTED_TARGETS})
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)

install(TARGETS ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Conversions and parameter reading without a roscore (parameters through a rostest below).
  catkin_add_gtest(${PROJECT_NAME}_conversions_test test/conversions_test.cpp)
  target_link_libraries(${PROJECT_NAME}_conversions_test ${PROJECT_NAME} gtest_main)
  catkin_add_gtest(${PROJECT_NAME}_lockstep_inputs_test test/lockstep_inputs_test.cpp)
  target_link_libraries(${PROJECT_NAME}_lockstep_inputs_test ${PROJECT_NAME} gtest_main)
  find_package(rostest REQUIRED)
  add_rostest_gtest(${PROJECT_NAME}_params_test test/params.test test/params_test.cpp)
  target_link_libraries(${PROJECT_NAME}_params_test ${PROJECT_NAME})
endif()
