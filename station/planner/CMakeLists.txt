# Sweep planning over the panel rows, the fleet's split into battery-sized sorties, and the
# plan's cost estimate. Pure: no DDS, no files.
sunfleet_library(planner
  SOURCES src/sweep.cpp src/energy.cpp src/fleet.cpp src/estimate.cpp
  DEPS sunfleet::field sunfleet::route sunfleet::camera sunfleet::flight Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS sunfleet::bounded_json fmt::fmt)
