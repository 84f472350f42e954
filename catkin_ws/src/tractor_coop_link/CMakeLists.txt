cmake_minimum_required(VERSION 3.10)
project(tractor_coop_link)

# The link library is ROS-free; catkin only exports it (and the generated LCM headers).
# The ROS packages are for the link nodes (nodes/) only: the library links tractor_coop_core alone.
find_package(catkin REQUIRED COMPONENTS diagnostic_msgs roscpp std_msgs tractor_coop_core tractor_coop_msgs
  tractor_coop_ros)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# C++ for lcm/*.lcm, generated at build time into the devel space so that other packages (the
# link nodes) include them as <tractor_coop_lcm/tractor_state_t.hpp>.
set(LCM_GEN_INCLUDE_DIR ${CATKIN_DEVEL_PREFIX}/include)
file(MAKE_DIRECTORY ${LCM_GEN_INCLUDE_DIR}/tractor_coop_lcm)
file(GLOB LCM_TYPES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lcm/*.lcm)
set(LCM_GEN_HEADERS)
foreach(lcm_file ${LCM_TYPES})
  get_filename_component(lcm_name ${lcm_file} NAME_WE)
  list(APPEND LCM_GEN_HEADERS ${LCM_GEN_INCLUDE_DIR}/tractor_coop_lcm/${lcm_name}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${LCM_GEN_HEADERS}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${LCM_GEN_INCLUDE_DIR} ${LCM_TYPES}
  DEPENDS ${LCM_TYPES}
  COMMENT "lcm-gen --cpp: tractor_coop_lcm types"
  VERBATIM)
add_custom_target(${PROJECT_NAME}_lcmgen DEPENDS ${LCM_GEN_HEADERS})

# The generated LCM headers live in the devel space (like generated ROS messages), so dependents
# see them; LCM and libsodium are linked into the library itself and need no export (their headers
# are in /usr/include).
#catkin_lint: ignore_once external_include_path
catkin_package(
  INCLUDE_DIRS include nodes/include ${LCM_GEN_INCLUDE_DIR}
  LIBRARIES ${PROJECT_NAME} ${PROJECT_NAME}_ros
  CATKIN_DEPENDS diagnostic_msgs roscpp std_msgs tractor_coop_core tractor_coop_msgs tractor_coop_ros
)

add_library(${PROJECT_NAME}
  src/PairingKey.cpp
  src/Clock.cpp
  src/Channels.cpp
  src/Envelope.cpp
  src/ReplayGuard.cpp
  src/LinkWatchdog.cpp
  src/LoopbackTransport.cpp
  src/LcmTransport.cpp
  src/UdpmWire.cpp
  src/UdpmTransport.cpp
  src/LinkLogRecorder.cpp
  src/SecureLink.cpp
  src/LinkConfig.cpp
  src/EstopRelay.cpp)
add_dependencies(${PROJECT_NAME} ${PROJECT_NAME}_lcmgen)
if(TRACTOR_COOP_SANITIZE)
  # liblcm's C++ wrapper (lcm-cpp-impl.hpp, instantiated here only) fails UBSan's vptr check in its
  # subscription callback; LcmTransport is the latency comparison's and the tests' liblcm peer, no
  # node uses it. Every other check stays on for this file.
  set_source_files_properties(src/LcmTransport.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
#catkin_lint: ignore_once external_directory
target_include_directories(${PROJECT_NAME} PUBLIC
  ${PROJECT_SOURCE_DIR}/include ${LCM_GEN_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME} PUBLIC
  ${tractor_coop_core_LIBRARIES} PkgConfig::LCM PkgConfig::SODIUM Threads::Threads yaml-cpp)
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)
set_target_properties(${PROJECT_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Writes a fresh 32-byte pairing key file with mode 0600.
add_executable(tractor_coop_keygen src/tractor_coop_keygen.cpp)
target_link_libraries(tractor_coop_keygen ${PROJECT_NAME})
target_compile_options(tractor_coop_keygen PRIVATE -Wall -Wextra -Werror)

# Records the link's traffic into an LCM log through the hardened receive path (not liblcm's).
add_executable(link_recorder src/link_recorder.cpp)
target_link_libraries(link_recorder ${PROJECT_NAME})
target_compile_options(link_recorder PRIVATE -Wall -Wextra -Werror)

# ROS side of the link (nodes/): message conversions, LinkEndpoint (link thread, diagnostics), and
# the link nodes. The cooperation server links tractor_coop_link_ros too.
add_library(${PROJECT_NAME}_ros nodes/src/Conversions.cpp nodes/src/EstopRelayBridge.cpp nodes/src/LinkEndpoint.cpp)
target_include_directories(${PROJECT_NAME}_ros PUBLIC ${PROJECT_SOURCE_DIR}/nodes/include)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})
target_compile_options(${PROJECT_NAME}_ros PRIVATE -Wall -Wextra -Werror)
foreach(node link_client link_relay)
  add_executable(${node} nodes/${node}_node.cpp)
  target_include_directories(${node} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${node} ${PROJECT_NAME}_ros)
  target_compile_options(${node} PRIVATE -Wall -Wextra -Werror)
endforeach()

install(TARGETS ${PROJECT_NAME} ${PROJECT_NAME}_ros link_client link_relay tractor_coop_keygen link_recorder
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY nodes/include/${PROJECT_NAME}_ros/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/${PROJECT_NAME}_ros)
install(FILES ${LCM_GEN_HEADERS} DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION}/tractor_coop_lcm)
install(FILES ${LCM_TYPES} DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/lcm)
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Latency benchmark (a timing program, run by scripts/bench, never by the tests).
file(GLOB LINK_BENCHES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
foreach(bench_src ${LINK_BENCHES})
  get_filename_component(bench_name ${bench_src} NAME_WE)
  add_executable(${bench_name} ${bench_src})
  target_link_libraries(${bench_name} ${PROJECT_NAME})
  target_compile_options(${bench_name} PRIVATE -Wall -Wextra -Werror)
endforeach()

if(CATKIN_ENABLE_TESTING)
  # Unit tests: in-memory loopback transport and a driven clock, no network, no sleeps.
  catkin_add_gtest(link_unit_test
    test/pairing_key_test.cpp
    test/envelope_test.cpp
    test/replay_guard_test.cpp
    test/watchdog_test.cpp
    test/secure_link_test.cpp
    test/link_config_test.cpp
    test/estop_relay_test.cpp
    test/udpm_wire_test.cpp
    test/UdpmFuzzBody.cpp)
  target_link_libraries(link_unit_test ${PROJECT_NAME} gtest_main)
  add_dependencies(link_unit_test tractor_coop_keygen)
  target_compile_definitions(link_unit_test PRIVATE
    TRACTOR_COOP_KEYGEN="$<TARGET_FILE:tractor_coop_keygen>"
    TRACTOR_COOP_LINK_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(link_unit_test PRIVATE -Wall -Wextra -Werror)
  # Rogue sender over real LCM UDP multicast on this host (ttl=0).
  catkin_add_gtest(link_lcm_test test/rogue_sender_test.cpp)
  target_link_libraries(link_lcm_test ${PROJECT_NAME} gtest_main)
  target_compile_options(link_lcm_test PRIVATE -Wall -Wextra -Werror)
  # Node-side conversions (CooperationCommand <-> CoopCommand <-> coop_command_t, state, diagnostics).
  catkin_add_gtest(link_conversions_test nodes/test/conversions_test.cpp)
  target_include_directories(link_conversions_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(link_conversions_test ${PROJECT_NAME}_ros gtest_main)
  target_compile_options(link_conversions_test PRIVATE -Wall -Wextra -Werror)
  # Both link nodes on one host and one roscore over LCM multicast (ttl=0, own port): no root needed.
  find_package(rostest REQUIRED)
  add_rostest(nodes/test/link_nodes.test DEPENDENCIES link_client link_relay tractor_coop_keygen)
endif()
