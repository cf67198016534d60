# Child processes, and the fleet as real processes: sunfleet-vehicle ×N, the station in-process or
# as sunfleet-station, on a random DDS domain.
sunfleet_test(test_process SOURCES test_process.cpp DEPS sunfleet::process TIMEOUT 60 LABELS process)

sunfleet_test(test_harness SOURCES fleet_fixture.cpp test_fleet.cpp
  DEPS sunfleet::process sunfleet::station nlohmann_json::nlohmann_json
  TIMEOUT 300 LABELS harness)
# The programs it runs, found next to it in build/bin.
add_dependencies(test_harness sunfleet-station sunfleet-vehicle)
