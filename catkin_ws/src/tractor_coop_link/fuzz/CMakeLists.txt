# libFuzzer target for the link's receive chain (UdpmParser -> parseEnvelope -> verifyTag ->
# lcm-gen decoders), built with clang outside the catkin workspace: scripts/fuzz configures it
#   cmake -S catkin_ws/src/tractor_coop_link/fuzz -B catkin_ws/build_fuzz -DCMAKE_CXX_COMPILER=clang++
# Not a catkin package (no package.xml): catkin_make never sees it.
cmake_minimum_required(VERSION 3.10)
project(tractor_coop_link_fuzz CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
find_program(LCM_GEN lcm-gen REQUIRED)

get_filename_component(LINK_DIR ${PROJECT_SOURCE_DIR}/.. ABSOLUTE)
get_filename_component(CORE_DIR ${LINK_DIR}/../tractor_coop_core ABSOLUTE)
set(GEN_DIR ${PROJECT_BINARY_DIR}/gen)
file(GLOB LCM_TYPES ${LINK_DIR}/lcm/*.lcm)
set(LCM_GEN_HEADERS)
foreach(lcm_file ${LCM_TYPES})
  get_filename_component(lcm_name ${lcm_file} NAME_WE)
  list(APPEND LCM_GEN_HEADERS ${GEN_DIR}/tractor_coop_lcm/${lcm_name}.hpp)
endforeach()
add_custom_command(OUTPUT ${LCM_GEN_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${GEN_DIR} ${LCM_TYPES}
  DEPENDS ${LCM_TYPES} VERBATIM)
add_custom_target(fuzz_lcmgen DEPENDS ${LCM_GEN_HEADERS})

# The receive chain's sources, compiled with coverage instrumentation and the sanitizers.
set(CHAIN_SOURCES
  ${CORE_DIR}/src/common/Validate.cpp
  ${LINK_DIR}/src/UdpmWire.cpp
  ${LINK_DIR}/src/Envelope.cpp
  ${LINK_DIR}/src/PairingKey.cpp
  ${LINK_DIR}/src/Channels.cpp
  ${LINK_DIR}/test/UdpmFuzzBody.cpp)
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

add_executable(udpm_fuzzer udpm_fuzzer.cpp ${CHAIN_SOURCES})
add_dependencies(udpm_fuzzer fuzz_lcmgen)
target_include_directories(udpm_fuzzer PRIVATE ${LINK_DIR}/include ${CORE_DIR}/include ${LINK_DIR}/test ${GEN_DIR})
target_compile_options(udpm_fuzzer PRIVATE -fsanitize=fuzzer ${SAN} -Wall -Wextra -Werror)
target_link_options(udpm_fuzzer PRIVATE -fsanitize=fuzzer ${SAN})
target_link_libraries(udpm_fuzzer PkgConfig::SODIUM)

# Writes the seed inputs (valid datagrams of every channel and kind, and the crash datagram).
add_executable(udpm_fuzz_seeds udpm_fuzz_seeds.cpp ${CHAIN_SOURCES})
add_dependencies(udpm_fuzz_seeds fuzz_lcmgen)
target_include_directories(udpm_fuzz_seeds PRIVATE ${LINK_DIR}/include ${CORE_DIR}/include ${LINK_DIR}/test ${GEN_DIR})
target_compile_options(udpm_fuzz_seeds PRIVATE -Wall -Wextra -Werror)
target_link_libraries(udpm_fuzz_seeds PkgConfig::SODIUM)
