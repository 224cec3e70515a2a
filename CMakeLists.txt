cmake_minimum_required(VERSION 3.25)
project(cdp_hide_and_seek VERSION 0.1.0 LANGUAGES CXX)

# Planning with Critical Decision Points: engine, tools and tests.
# Every dependency comes from Debian's packages (see scripts/setup).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CDP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CDP_WERROR "Treat warnings as errors" ON)
# Timings under the sanitizers mean nothing, and the load generator is the slowest file of the
# project to compile, so the sanitizer build (scripts/build --sanitize) leaves the benchmarks out.
option(CDP_BUILD_BENCHMARKS "Build cdp-bench and cdp-server-load" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_library(cdp_warnings INTERFACE)
target_compile_options(cdp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                              -Wno-sign-conversion)
# GCC 12 reports -Wrestrict inside libstdc++ for plain string concatenation at -O3 (GCC bug
# 105651), a false positive in code that is not ours.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(cdp_warnings INTERFACE -Wno-restrict)
endif()
if(CDP_WERROR)
  target_compile_options(cdp_warnings INTERFACE -Werror)
endif()
if(CDP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
# Debian's full libopencv-dev (which carries OpenCV's CMake config) pulls ~250 packages; the
# three module packages we need ship headers and libraries only, so we import them by hand.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(cdp_opencv INTERFACE)
foreach(module core imgproc imgcodecs)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  target_link_libraries(cdp_opencv INTERFACE ${OPENCV_${module}_LIBRARY})
endforeach()
target_include_directories(cdp_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})

# Where the shipped maps live, so that tools find them by name from any working directory.
set(CDP_MAPS_DIR ${CMAKE_SOURCE_DIR}/maps)

add_subdirectory(engine)
add_subdirectory(session)
add_subdirectory(server)
add_subdirectory(client/desktop)
add_subdirectory(client/web)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
