# One fuzz target per reader of outside data: each feeds arbitrary bytes to one parser or
# validator and fails on anything but the documented std::invalid_argument / std::runtime_error:
# a crash, a broken promise the target checks, or (in the clang build) a finding of ASan or UBSan.
#
# Two builds of the same targets:
# - with -DSUNFLEET_FUZZ=ON (clang, `./scripts/run fuzz`): libFuzzer's coverage-guided search;
# - in every other build: fuzz_smoke.<target> ctest cases, which run the target's entry point over
#   its seeds and saved crash inputs, then for a few seconds over seeded random edits of them
#   (smoke_main.cpp). That is the short run CI makes; it finds shallow faults only.
# Crashes found become inputs in tests/fuzz/regressions/<target>/, which both runs replay first.
# Seeds: the files that SEEDS globs name (relative to the source tree); their list is written to
# <build>/fuzz/<target>.seeds for scripts/fuzz.
find_path(SUNFLEET_FUZZED_DATA_PROVIDER fuzzer/FuzzedDataProvider.h
          PATHS /usr/lib/llvm-14/lib/clang/14.0.6/include /usr/lib/llvm-16/lib/clang/16/include
          DOC "clang's header-only FuzzedDataProvider (Debian's libclang-rt-14-dev)")
if(NOT SUNFLEET_FUZZED_DATA_PROVIDER)
  message(FATAL_ERROR "fuzzer/FuzzedDataProvider.h not found: install libclang-rt-14-dev (scripts/deps does)")
endif()
# The header alone, in a folder of its own: clang's include folder also holds clang's own
# stddef.h and the like, which gcc must not see.
set(fuzz_include ${CMAKE_BINARY_DIR}/fuzz/include)
configure_file(${SUNFLEET_FUZZED_DATA_PROVIDER}/fuzzer/FuzzedDataProvider.h ${fuzz_include}/fuzzer/FuzzedDataProvider.h
               COPYONLY)

function(sunfleet_fuzz name)
  cmake_parse_arguments(ARG "" "" "DEPS;SEEDS" ${ARGN})
  set(seeds "")
  foreach(pattern ${ARG_SEEDS})
    file(GLOB matched ${PROJECT_SOURCE_DIR}/${pattern})
    list(APPEND seeds ${matched})
  endforeach()
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  if(IS_DIRECTORY ${regressions})
    list(APPEND seeds ${regressions})
  endif()
  string(REPLACE ";" "\n" seed_lines "${seeds}")
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz/${name}.seeds "${seed_lines}\n")

  if(SUNFLEET_FUZZ)
    add_executable(${name} ${name}.cpp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(SUNFLEET_FUZZ_TARGETS ${SUNFLEET_FUZZ_TARGETS} ${name} PARENT_SCOPE)
  else()
    add_executable(${name} ${name}.cpp smoke_main.cpp)
    add_test(NAME fuzz_smoke.${name} COMMAND ${name} --seconds 3 ${seeds})
    set_tests_properties(fuzz_smoke.${name} PROPERTIES TIMEOUT 60 LABELS fuzz-smoke)
  endif()
  target_include_directories(${name} SYSTEM PRIVATE ${fuzz_include})
  target_link_libraries(${name} PRIVATE sunfleet_warnings ${ARG_DEPS})
endfunction()

sunfleet_fuzz(fuzz_json DEPS sunfleet::bounded_json
              SEEDS common/field/data/*.json common/flight/data/*.json)
sunfleet_fuzz(fuzz_field DEPS sunfleet::field sunfleet::bounded_json
              SEEDS common/field/data/default_field.json tests/harness/data/field_harness.json)
sunfleet_fuzz(fuzz_truth DEPS sunfleet::field sunfleet::bounded_json SEEDS common/field/data/default_truth.json)
sunfleet_fuzz(fuzz_params DEPS sunfleet::flight sunfleet::bounded_json SEEDS common/flight/data/default_params.json)
sunfleet_fuzz(fuzz_gains DEPS sunfleet::flight sunfleet::bounded_json SEEDS common/flight/data/gains_*.json)
sunfleet_fuzz(fuzz_camera DEPS sunfleet::vehicle sunfleet::bounded_json SEEDS common/camera/data/default_camera.json)
sunfleet_fuzz(fuzz_plan_file DEPS sunfleet::station SEEDS tests/harness/data/plan_cli_*.json)
sunfleet_fuzz(fuzz_telemetry DEPS sunfleet::station_node)
sunfleet_fuzz(fuzz_mission_plan DEPS sunfleet::dds sunfleet::vehicle)
sunfleet_fuzz(fuzz_camera_frame DEPS sunfleet::inspection)
sunfleet_fuzz(fuzz_recording DEPS sunfleet::recording sunfleet::dds)
sunfleet_fuzz(fuzz_report_store DEPS sunfleet::report_store)
if(SUNFLEET_FUZZ)
  add_custom_target(fuzz_targets DEPENDS ${SUNFLEET_FUZZ_TARGETS})
endif()
