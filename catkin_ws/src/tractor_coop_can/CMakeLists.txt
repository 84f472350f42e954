cmake_minimum_required(VERSION 3.10)
project(tractor_coop_can)

# The library (codec, drivers, candump logger, EcuStub) is plain C++17 on <linux/can.h> and the
# core (InvalidInput, validation, VehiclePlant); it links the core only, never ROS. Only the
# ecu_stub node links roscpp.
find_package(catkin REQUIRED COMPONENTS diagnostic_updater geometry_msgs roscpp tractor_coop_core tractor_coop_msgs tractor_coop_ros)
find_package(Threads REQUIRED)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  # roscpp/geometry_msgs only for the node; the exported library links tractor_coop_core alone.
  CATKIN_DEPENDS diagnostic_updater geometry_msgs roscpp tractor_coop_core tractor_coop_msgs
)

include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

add_library(${PROJECT_NAME}
  src/CanFrame.cpp
  src/CandumpLogger.cpp
  src/DescriptorCanDriver.cpp
  src/EcuStub.cpp
  src/FrameDecoder.cpp
  src/FrameListener.cpp
  src/IsoMessages.cpp
  src/J1939Id.cpp
  src/LoopbackCanBus.cpp
  src/SocketCanDriver.cpp
)
target_link_libraries(${PROJECT_NAME} ${tractor_coop_core_LIBRARIES} Threads::Threads)
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)
set_target_properties(${PROJECT_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The simulated tractor ECU node (thin ROS wrapper around EcuStub).
add_executable(ecu_stub nodes/ecu_stub_node.cpp)
target_link_libraries(ecu_stub ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(ecu_stub ${catkin_EXPORTED_TARGETS})
target_compile_options(ecu_stub PRIVATE -Wall -Wextra -Werror)

# candump / cansend for the loopback bus.
add_executable(loopback_can tools/loopback_can.cpp)
target_link_libraries(loopback_can ${PROJECT_NAME})
target_compile_options(loopback_can PRIVATE -Wall -Wextra -Werror)

install(TARGETS ecu_stub loopback_can RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  file(GLOB CAN_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/*_test.cpp)
  catkin_add_gtest(can_test ${CAN_TESTS})
  target_link_libraries(can_test ${PROJECT_NAME} gtest_main)
  target_compile_options(can_test PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(can_test PRIVATE LOOPBACK_CAN_TOOL="$<TARGET_FILE:loopback_can>")
  add_dependencies(can_test loopback_can)

  # The ecu_stub node against a navigator stand-in on a loopback bus.
  find_package(rostest REQUIRED)
  add_rostest_gtest(ecu_stub_rostest test/ecu_stub.test test/ecu_stub_rostest.cpp)
  target_link_libraries(ecu_stub_rostest ${PROJECT_NAME} ${catkin_LIBRARIES})
  target_compile_options(ecu_stub_rostest PRIVATE -Wall -Wextra -Werror)
  add_dependencies(ecu_stub_rostest ecu_stub)
endif()
