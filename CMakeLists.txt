cmake_minimum_required(VERSION 3.25)
project(sunfleet VERSION 0.1.0 LANGUAGES CXX)

# One build for every process of the fleet. Programs land in build/bin; shared data
# files (default parameters, gains, fields) in build/share/sunfleet.
option(SUNFLEET_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(SUNFLEET_BENCHMARKS "Build the Google Benchmark programs in tests/bench" ON)
# A clang build of its own (build-fuzz, `./scripts/run fuzz`): everything instrumented for
# libFuzzer with ASan and UBSan, and the fuzz targets of tests/fuzz.
option(SUNFLEET_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(SUNFLEET_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# A gcc build of its own with sanitizers on every target (`./scripts/run sanitize`): "address,undefined"
# (build-asan) or "thread" (build-tsan). The default build leaves it empty.
set(SUNFLEET_SANITIZE "" CACHE STRING "Sanitizers for every target: address,undefined or thread (empty: none)")
# Every ctest timeout is multiplied by this; the sanitizer builds set it to their slowdown, and the
# job hands the same factor to the tests' own waits (SUNFLEET_TEST_TIME_SCALE in the environment).
set(SUNFLEET_TEST_TIME_SCALE 1 CACHE STRING "Factor on every ctest timeout (slow instrumented builds)")
if(SUNFLEET_SANITIZE)
  if(SUNFLEET_FUZZ)
    message(FATAL_ERROR "SUNFLEET_SANITIZE and SUNFLEET_FUZZ are separate builds: choose one")
  endif()
  if(SUNFLEET_SANITIZE MATCHES "thread" AND SUNFLEET_SANITIZE MATCHES "address")
    message(FATAL_ERROR "SUNFLEET_SANITIZE: thread and address cannot be combined (${SUNFLEET_SANITIZE})")
  endif()
  # Frame pointers for whole stack traces in every report.
  add_compile_options(-fsanitize=${SUNFLEET_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SUNFLEET_SANITIZE})
  if(SUNFLEET_SANITIZE MATCHES "undefined")
    # Undefined behaviour ends the program, so that it fails its test instead of scrolling by.
    add_compile_options(-fno-sanitize-recover=all)
  endif()
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# RelWithDebInfo defaults to -O2; the 1 kHz model loop and the PSO want -O3. Line tables only
# (-g1): backtraces and profiles keep file:line, and a build takes about a third of the disk that
# full debug information does (which had filled a CI machine's disk).
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g1 -DNDEBUG")
if(SUNFLEET_SANITIZE)
  # -O1 and line tables only: an instrumented build of every target compiles in far less time, and
  # reports keep exact file:line frames.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(SUNFLEET_SHARE_DIR ${CMAKE_BINARY_DIR}/share/sunfleet)
set(SUNFLEET_ARTIFACT_DIR ${CMAKE_BINARY_DIR}/artifacts)
file(MAKE_DIRECTORY ${SUNFLEET_SHARE_DIR} ${SUNFLEET_ARTIFACT_DIR})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets Charts)
find_package(GTest REQUIRED)
if(SUNFLEET_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
# Debian's per-module OpenCV packages ship no CMake config: one imported target for the
# modules the camera renderer and the detector use.
find_path(SUNFLEET_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(opencv::opencv INTERFACE IMPORTED)
target_include_directories(opencv::opencv SYSTEM INTERFACE ${SUNFLEET_OPENCV_INCLUDE_DIR})
foreach(module core imgproc imgcodecs)
  find_library(SUNFLEET_OPENCV_${module} opencv_${module} REQUIRED)
  target_link_libraries(opencv::opencv INTERFACE ${SUNFLEET_OPENCV_${module}})
endforeach()

# Warnings for the project's own code only; imported targets' headers are SYSTEM.
add_library(sunfleet_warnings INTERFACE)
target_compile_options(sunfleet_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${SUNFLEET_WERROR}>:-Werror>)

# sunfleet_library(NAME SOURCES ... DEPS ...): a library with its public headers in
# include/sunfleet/<name>/, linked as sunfleet::<name>.
function(sunfleet_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sunfleet_${name} ${ARG_SOURCES})
  add_library(sunfleet::${name} ALIAS sunfleet_${name})
  target_include_directories(sunfleet_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(sunfleet_${name} PUBLIC ${ARG_DEPS} PRIVATE sunfleet_warnings ${ARG_PRIVATE_DEPS})
endfunction()

# sunfleet_program(NAME SOURCES ... DEPS ...): an executable in build/bin.
function(sunfleet_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE sunfleet_warnings ${ARG_DEPS})
  set_property(GLOBAL APPEND PROPERTY SUNFLEET_PROGRAMS ${name})
endfunction()

# sunfleet_share(FILES ...): data files copied into build/share/sunfleet at build time,
# where programs find them relative to their own location.
function(sunfleet_share target)
  cmake_parse_arguments(ARG "" "" "FILES" ${ARGN})
  foreach(f ${ARG_FILES})
    get_filename_component(base ${f} NAME)
    add_custom_command(OUTPUT ${SUNFLEET_SHARE_DIR}/${base}
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${SUNFLEET_SHARE_DIR}/${base}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    list(APPEND outs ${SUNFLEET_SHARE_DIR}/${base})
  endforeach()
  add_custom_target(${target} ALL DEPENDS ${outs})
  set_property(GLOBAL APPEND PROPERTY SUNFLEET_PROGRAMS ${target})
endfunction()

enable_testing()
include(GoogleTest)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(vehicle_sim)
add_subdirectory(station)
option(SUNFLEET_GUI "Build sunfleet-gui, the Qt6 ground station" ON)
if(SUNFLEET_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(tests)

# `programs`: every program with its shared data and nothing else, so that the demo need not
# wait for the tests and benchmarks to compile.
get_property(sunfleet_programs GLOBAL PROPERTY SUNFLEET_PROGRAMS)
add_custom_target(programs)
add_dependencies(programs ${sunfleet_programs})
