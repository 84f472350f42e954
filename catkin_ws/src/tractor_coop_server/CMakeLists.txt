cmake_minimum_required(VERSION 3.10)
project(tractor_coop_server)

find_package(catkin REQUIRED COMPONENTS diagnostic_updater roscpp tractor_coop_core tractor_coop_link tractor_coop_msgs tractor_coop_ros)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS diagnostic_updater roscpp tractor_coop_core tractor_coop_link tractor_coop_msgs tractor_coop_ros
)

# The server logic without ROS (observations in, commands and status out; tested without a roscore).
add_library(${PROJECT_NAME} src/CooperationServer.cpp)
target_link_libraries(${PROJECT_NAME} ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)

add_executable(server nodes/server_node.cpp)
set_target_properties(server PROPERTIES OUTPUT_NAME ${PROJECT_NAME})
target_link_libraries(server ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(server ${catkin_EXPORTED_TARGETS})
target_compile_options(server PRIVATE -Wall -Wextra -Werror)

install(TARGETS server ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test test/cooperation_server_test.cpp)
  target_link_libraries(${PROJECT_NAME}_test ${PROJECT_NAME} gtest_main)
  target_compile_definitions(${PROJECT_NAME}_test PRIVATE TRACTOR_COOP_REPO_DIR="${PROJECT_SOURCE_DIR}/../../..")
  target_compile_options(${PROJECT_NAME}_test PRIVATE -Wall -Wextra -Werror)
  # One host: a fake RT1 link client and a fake RT2 state publisher (python) against the real server.
  find_package(rostest REQUIRED)
  add_rostest(test/server.test DEPENDENCIES server)
  add_rostest(test/server_sim.test DEPENDENCIES server)
endif()
