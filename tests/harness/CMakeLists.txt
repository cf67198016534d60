# Child processes, and the fleet as real processes: sunfleet-vehicle ×N, the station in-process or
# as sunfleet-station, on a random DDS domain.
sunfleet_test(test_process SOURCES test_process.cpp DEPS sunfleet::process TIMEOUT 60 LABELS process)

sunfleet_test(test_harness SOURCES fleet_fixture.cpp test_fleet.cpp
  DEPS sunfleet::process sunfleet::station_node nlohmann_json::nlohmann_json
  TIMEOUT 300 LABELS harness threads)
# The programs it runs, found next to it in build/bin.
add_dependencies(test_harness sunfleet-station sunfleet-vehicle)

# sunfleet-station spawn as a process supervising vehicle processes.
sunfleet_test(test_spawn SOURCES fleet_fixture.cpp test_spawn.cpp
  DEPS sunfleet::process sunfleet::station_node nlohmann_json::nlohmann_json
  TIMEOUT 120 LABELS harness)
add_dependencies(test_spawn sunfleet-station sunfleet-vehicle)

# One drone with its camera, `sunfleet-station inspect` and `score`, as processes.
sunfleet_test(test_inspection_e2e SOURCES fleet_fixture.cpp test_inspection_e2e.cpp
  DEPS sunfleet::process sunfleet::station_node sunfleet::dds sunfleet::field sunfleet::report_store
    nlohmann_json::nlohmann_json
  TIMEOUT 120 LABELS harness)
add_dependencies(test_inspection_e2e sunfleet-station sunfleet-vehicle)

# sunfleet-station mission with vehicle processes: coverage, a drone killed, the station restarted.
sunfleet_test(test_mission_e2e SOURCES fleet_fixture.cpp test_mission.cpp
  DEPS sunfleet::process sunfleet::station_node sunfleet::planner sunfleet::field sunfleet::report_store sunfleet::inspection
    sunfleet::recording sunfleet::cli fmt::fmt nlohmann_json::nlohmann_json
  TIMEOUT 300 LABELS harness SERIAL)
add_dependencies(test_mission_e2e sunfleet-station sunfleet-vehicle)

# sunfleet-replay: a live mission recorded, replayed, reprocessed; timing, a killed recorder, damaged files,
# the MCAP export read back.
# @mcap/core reads the MCAP exports back: installed into build/npm once, when node and npm exist.
# A failed install leaves build/npm/npm.log and the MCAP test says so.
set(SUNFLEET_NPM_DIR ${CMAKE_BINARY_DIR}/npm)
find_program(SUNFLEET_NPM npm)
if(SUNFLEET_NPM)
  add_custom_command(OUTPUT ${SUNFLEET_NPM_DIR}/npm.stamp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SUNFLEET_NPM_DIR}
    COMMAND sh -c "'${SUNFLEET_NPM}' install --no-audit --no-fund --prefix '${SUNFLEET_NPM_DIR}' @mcap/core@2 > '${SUNFLEET_NPM_DIR}/npm.log' 2>&1 || echo 'npm install @mcap/core failed: see ${SUNFLEET_NPM_DIR}/npm.log'"
    COMMAND ${CMAKE_COMMAND} -E touch ${SUNFLEET_NPM_DIR}/npm.stamp
    COMMENT "npm install @mcap/core into build/npm"
    VERBATIM)
  add_custom_target(mcap_core_npm DEPENDS ${SUNFLEET_NPM_DIR}/npm.stamp)
endif()

sunfleet_test(test_replay_e2e SOURCES fleet_fixture.cpp test_replay_e2e.cpp
  DEPS sunfleet::replay sunfleet::recording sunfleet::dds sunfleet::station_node sunfleet::process
    nlohmann_json::nlohmann_json
  TIMEOUT 400 LABELS harness SERIAL)
target_compile_definitions(test_replay_e2e PRIVATE SUNFLEET_NPM_DIR="${SUNFLEET_NPM_DIR}"
  SUNFLEET_MCAP_SCRIPT="${CMAKE_SOURCE_DIR}/tests/replay/mcap_read.cjs")
add_dependencies(test_replay_e2e sunfleet-replay sunfleet-station sunfleet-vehicle)
if(SUNFLEET_NPM)
  add_dependencies(test_replay_e2e mcap_core_npm)
endif()

# A mission across two network namespaces over a lossy, slow link and one that blacks out (root
# only): iptables and link_delay impair it.
if(TARGET link_delay)
  sunfleet_test(test_lossy_link SOURCES test_lossy_link.cpp
    DEPS sunfleet::process sunfleet::field sunfleet::planner sunfleet::report_store sunfleet::inspection
      nlohmann_json::nlohmann_json
    TIMEOUT 240 LABELS harness faults SERIAL)
  target_compile_definitions(test_lossy_link PRIVATE
    SUNFLEET_VEHICLE_BIN="$<TARGET_FILE:sunfleet-vehicle>"
    SUNFLEET_STATION_BIN="$<TARGET_FILE:sunfleet-station>"
    SUNFLEET_LINK_DELAY_BIN="$<TARGET_FILE:link_delay>")
  add_dependencies(test_lossy_link sunfleet-vehicle sunfleet-station link_delay)
endif()
