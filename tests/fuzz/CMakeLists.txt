# libFuzzer targets, one per reader of outside data, built only in a separate clang build with
# -DSUNFLEET_FUZZ=ON (`./scripts/run fuzz`): each feeds arbitrary bytes to one parser or validator
# and fails on anything but the documented std::invalid_argument / std::runtime_error, a crash, or a
# finding of ASan or UBSan. Crashes found become inputs in tests/fuzz/regressions/<target>/, which
# every run replays first.
function(sunfleet_fuzz name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE sunfleet_warnings ${ARG_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(SUNFLEET_FUZZ_TARGETS ${SUNFLEET_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

sunfleet_fuzz(fuzz_json DEPS sunfleet::bounded_json)
sunfleet_fuzz(fuzz_field DEPS sunfleet::field sunfleet::bounded_json)
sunfleet_fuzz(fuzz_truth DEPS sunfleet::field sunfleet::bounded_json)
sunfleet_fuzz(fuzz_params DEPS sunfleet::flight sunfleet::bounded_json)
sunfleet_fuzz(fuzz_gains DEPS sunfleet::flight sunfleet::bounded_json)
sunfleet_fuzz(fuzz_plan_file DEPS sunfleet::station)
sunfleet_fuzz(fuzz_telemetry DEPS sunfleet::station)
add_custom_target(fuzz_targets DEPENDS ${SUNFLEET_FUZZ_TARGETS})
