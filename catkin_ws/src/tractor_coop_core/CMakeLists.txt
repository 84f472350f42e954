cmake_minimum_required(VERSION 3.10)
project(tractor_coop_core)

# ROS-free core: catkin is used only to export the library to the other packages.
find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FCL REQUIRED IMPORTED_TARGET fcl)
find_package(ompl REQUIRED)
find_package(yaml-cpp REQUIRED)
# Real fields: GDAL/OGR reads the formats, GEOS (C API) does the geometry, GeographicLib projects
# lon/lat (Debian's libgeographiclib-dev ships no CMake package config; found directly).
find_package(GDAL REQUIRED)
find_package(GEOS 3.11 REQUIRED)
find_path(GeographicLib_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
find_library(GeographicLib_LIBRARY NAMES GeographicLib Geographic REQUIRED)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  DEPENDS EIGEN3
  CFG_EXTRAS tractor_coop_sanitize.cmake
)
include(cmake/tractor_coop_sanitize.cmake)

# One library; sources are grouped by topic directory (common, safety, planning, ...).
# Developers may build a subset while other topics are mid-change:
#   -DCORE_ONLY_TOPICS="common;safety" -DCORE_ONLY_TOOLS="" -DCORE_ONLY_BENCHES="safety_bench"
set(CORE_ALL_TOPICS common safety planning vehicle control coop sim)
if(DEFINED CORE_ONLY_TOPICS)
  set(CORE_TOPICS ${CORE_ONLY_TOPICS})
else()
  set(CORE_TOPICS ${CORE_ALL_TOPICS})
endif()
set(CORE_SOURCES)
foreach(topic ${CORE_TOPICS})
  file(GLOB topic_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${topic}/*.cpp)
  list(APPEND CORE_SOURCES ${topic_sources})
endforeach()
add_library(${PROJECT_NAME} ${CORE_SOURCES})
target_include_directories(${PROJECT_NAME} PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(${PROJECT_NAME} SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS} ${GeographicLib_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME} PUBLIC Eigen3::Eigen PkgConfig::FCL yaml-cpp PRIVATE ${OMPL_LIBRARIES}
  GDAL::GDAL GEOS::geos_c ${GeographicLib_LIBRARY})
target_compile_options(${PROJECT_NAME} PRIVATE -Wall -Wextra -Werror)
set_target_properties(${PROJECT_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Command-line tools: tools/<name>.cpp becomes executable <name>.
file(GLOB CORE_TOOLS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.cpp)
if(DEFINED CORE_ONLY_TOOLS)
  list(FILTER CORE_TOOLS INCLUDE REGEX "/(${CORE_ONLY_TOOLS})\\.cpp$")
  if(CORE_ONLY_TOOLS STREQUAL "")
    set(CORE_TOOLS)
  endif()
endif()
foreach(tool_src ${CORE_TOOLS})
  get_filename_component(tool_name ${tool_src} NAME_WE)
  add_executable(${tool_name} ${tool_src})
  target_link_libraries(${tool_name} ${PROJECT_NAME})
  if(tool_name STREQUAL "tractor_coop_plan")
    # PNG output of the plan; cairo is linked to this tool only, not to the core library.
    pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
    target_link_libraries(${tool_name} PkgConfig::CAIRO)
  endif()
  target_compile_options(${tool_name} PRIVATE -Wall -Wextra -Werror)
  install(TARGETS ${tool_name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

install(TARGETS ${PROJECT_NAME}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# Micro-benchmarks (google benchmark), run by scripts/bench, never by the tests.
if(CATKIN_ENABLE_TESTING)
  find_package(benchmark REQUIRED)
  file(GLOB CORE_BENCHES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  if(DEFINED CORE_ONLY_BENCHES)
    list(FILTER CORE_BENCHES INCLUDE REGEX "/(${CORE_ONLY_BENCHES})\\.cpp$")
    if(CORE_ONLY_BENCHES STREQUAL "")
      set(CORE_BENCHES)
    endif()
  endif()
  foreach(bench_src ${CORE_BENCHES})
    get_filename_component(bench_name ${bench_src} NAME_WE)
    add_executable(${bench_name} ${bench_src})
    target_link_libraries(${bench_name} ${PROJECT_NAME} benchmark::benchmark)
    target_compile_options(${bench_name} PRIVATE -Wall -Wextra -Werror)
  endforeach()
endif()

# One gtest executable per topic directory: test/<topic>/*_test.cpp -> core_<topic>_test.
if(CATKIN_ENABLE_TESTING)
  foreach(topic ${CORE_TOPICS})
    set(topic_dir ${PROJECT_SOURCE_DIR}/test/${topic})
    if(IS_DIRECTORY "${topic_dir}")
      file(GLOB topic_tests CONFIGURE_DEPENDS ${topic_dir}/*_test.cpp)
      if(topic_tests)
        catkin_add_gtest(core_${topic}_test ${topic_tests}
          WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
        target_link_libraries(core_${topic}_test ${PROJECT_NAME} gtest_main)
        target_compile_definitions(core_${topic}_test PRIVATE
          TRACTOR_COOP_REPO_DIR="${PROJECT_SOURCE_DIR}/../../..")
        target_compile_options(core_${topic}_test PRIVATE -Wall -Wextra -Werror)
      endif()
    endif()
  endforeach()
endif()
