# The sweep planner and the fleet allocation against the camera geometry and the vehicle's own
# trajectory generator and battery model.
sunfleet_test(test_planner SOURCES test_sweep.cpp test_fleet_plan.cpp
  DEPS sunfleet::planner sunfleet::camera sunfleet::field sunfleet::flight sunfleet::vehicle
  TIMEOUT 120 LABELS planner)
