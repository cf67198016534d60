# The mission state against the real planner and a real station database file.
sunfleet_test(test_mission SOURCES test_mission.cpp
  DEPS sunfleet::mission sunfleet::planner sunfleet::field sunfleet::report_store
  TIMEOUT 60 LABELS mission)

# MissionRunner against a fake fleet link (station::FleetLink) and a real station database file.
sunfleet_test(test_runner SOURCES test_runner.cpp
  DEPS sunfleet::mission sunfleet::planner sunfleet::field sunfleet::report_store
  TIMEOUT 60 LABELS mission)
