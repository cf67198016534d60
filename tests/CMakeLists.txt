# sunfleet_test(NAME SOURCES ... DEPS ... [LABELS ...] [SERIAL]): a GoogleTest program whose
# cases ctest discovers one by one. SERIAL cases run with no other test beside them: whole
# missions flown at many times real time, whose recovery deadlines a loaded machine would blur.
function(sunfleet_test name)
  cmake_parse_arguments(ARG "SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE sunfleet_warnings GTest::gtest_main ${ARG_DEPS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    SUNFLEET_SHARE_DIR="${SUNFLEET_SHARE_DIR}"
    SUNFLEET_ARTIFACT_DIR="${SUNFLEET_ARTIFACT_DIR}"
    SUNFLEET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}" RUN_SERIAL ${ARG_SERIAL})
endfunction()

add_subdirectory(cli)
add_subdirectory(flight)
add_subdirectory(tune)
add_subdirectory(plot)
add_subdirectory(dds)
add_subdirectory(field)
add_subdirectory(camera)
add_subdirectory(vehicle)
add_subdirectory(renderer)
add_subdirectory(detector)
add_subdirectory(station)
add_subdirectory(report_store)
add_subdirectory(recording)
add_subdirectory(replay)
add_subdirectory(inspection)
add_subdirectory(planner)
add_subdirectory(mission)
add_subdirectory(harness)
add_subdirectory(security)
if(SUNFLEET_GUI)
  add_subdirectory(gui)
endif()
if(SUNFLEET_BENCHMARKS)
  add_subdirectory(bench)
endif()
