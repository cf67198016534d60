# sunfleet_test(NAME SOURCES ... DEPS ... [LABELS ...] [SERIAL]): a GoogleTest program whose
# cases ctest discovers one by one. SERIAL cases run with no other test beside them: whole
# missions flown at many times real time, whose recovery deadlines a loaded machine would blur.
# The label `threads` marks the tests of DDS callbacks and threads that the ThreadSanitizer build
# runs (target `threaded_tests`, `./scripts/run sanitize`).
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
  math(EXPR timeout "${ARG_TIMEOUT} * ${SUNFLEET_TEST_TIME_SCALE}")
  math(EXPR discovery_timeout "30 * ${SUNFLEET_TEST_TIME_SCALE}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT ${discovery_timeout}
    PROPERTIES TIMEOUT ${timeout} RUN_SERIAL ${ARG_SERIAL})
  # The labels are set by a file ctest reads after the discovered cases: gtest_discover_tests
  # (CMake 3.25) writes its PROPERTIES as one flat list, so a second label became a property
  # name and every case kept only its first label (`ctest -L threads` found none).
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${labels_file}
    "foreach(test IN LISTS ${name}_TESTS)\n  set_tests_properties(\"\${test}\" PROPERTIES LABELS \"${ARG_LABELS}\")\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  if("threads" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY SUNFLEET_THREADED_TESTS ${name})
  endif()
endfunction()

# Test tooling that is built, not a header: link_delay.
add_subdirectory(support/link_delay)
add_subdirectory(bounded_json)
add_subdirectory(cli)
add_subdirectory(install)
add_subdirectory(flight)
add_subdirectory(tune)
add_subdirectory(plot)
add_subdirectory(dds)
add_subdirectory(interop)
add_subdirectory(field)
add_subdirectory(camera)
add_subdirectory(route)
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
add_subdirectory(fuzz)

get_property(sunfleet_threaded_tests GLOBAL PROPERTY SUNFLEET_THREADED_TESTS)
add_custom_target(threaded_tests)
add_dependencies(threaded_tests ${sunfleet_threaded_tests})
