# Child processes, and the fleet as real processes: sunfleet-vehicle ×N, the station in-process or
# as sunfleet-station, on a random DDS domain.
sunfleet_test(test_process SOURCES test_process.cpp DEPS sunfleet::process TIMEOUT 60 LABELS process)

sunfleet_test(test_harness SOURCES fleet_fixture.cpp test_fleet.cpp
  DEPS sunfleet::process sunfleet::station nlohmann_json::nlohmann_json
  TIMEOUT 300 LABELS harness)
# The programs it runs, found next to it in build/bin.
add_dependencies(test_harness sunfleet-station sunfleet-vehicle)

# sunfleet-station spawn as a process supervising vehicle processes.
sunfleet_test(test_spawn SOURCES fleet_fixture.cpp test_spawn.cpp
  DEPS sunfleet::process sunfleet::station nlohmann_json::nlohmann_json
  TIMEOUT 120 LABELS harness)
add_dependencies(test_spawn sunfleet-station sunfleet-vehicle)

# One drone with its camera, `sunfleet-station inspect` and `score`, as processes.
sunfleet_test(test_inspection_e2e SOURCES fleet_fixture.cpp test_inspection_e2e.cpp
  DEPS sunfleet::process sunfleet::station sunfleet::dds sunfleet::field sunfleet::report_store
    nlohmann_json::nlohmann_json
  TIMEOUT 120 LABELS harness)
add_dependencies(test_inspection_e2e sunfleet-station sunfleet-vehicle)

# sunfleet-station mission with vehicle processes: coverage, a drone killed, the station restarted.
sunfleet_test(test_mission_e2e SOURCES fleet_fixture.cpp test_mission.cpp
  DEPS sunfleet::process sunfleet::station sunfleet::planner sunfleet::field sunfleet::report_store sunfleet::inspection
    sunfleet::recording nlohmann_json::nlohmann_json
  TIMEOUT 300 LABELS harness SERIAL)
add_dependencies(test_mission_e2e sunfleet-station sunfleet-vehicle)
