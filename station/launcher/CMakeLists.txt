# Simulated fleets as sunfleet-vehicle child processes: started at spread home points,
# watched, stopped. Shared by sunfleet-station spawn / mission --spawn and the GUI.
sunfleet_library(launcher
  SOURCES src/launcher.cpp
  DEPS sunfleet::field sunfleet::process Eigen3::Eigen
  PRIVATE_DEPS sunfleet::fleet sunfleet::planner sunfleet::log sunfleet::bounded_json)
