# The mission state against the real planner and a real station database file.
sunfleet_test(test_mission SOURCES test_mission.cpp
  DEPS sunfleet::mission sunfleet::planner sunfleet::field sunfleet::report_store
  TIMEOUT 60 LABELS mission)
