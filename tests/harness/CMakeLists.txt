# Child processes, and the fleet as real processes: sunfleet-vehicle ×N, the station in-process or
# as sunfleet-station, on a random DDS domain.
sunfleet_test(test_process SOURCES test_process.cpp DEPS sunfleet::process TIMEOUT 60 LABELS process)

sunfleet_test(test_harness SOURCES fleet_fixture.cpp test_fleet.cpp
  DEPS sunfleet::process sunfleet::station nlohmann_json::nlohmann_json
  TIMEOUT 300 LABELS harness dds)
add_dependencies(test_harness sunfleet-station)
# The vehicle is another engineer's target; until it exists the harness builds without it.
if(TARGET sunfleet-vehicle)
  add_dependencies(test_harness sunfleet-vehicle)
endif()
