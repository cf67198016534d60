# Shortest flights in the field's plane around the no-fly zones, inside the geofence: the
# planner's transit legs and the vehicle's own way home. Pure: no DDS, no files.
sunfleet_library(route
  SOURCES src/route.cpp
  DEPS sunfleet::field Eigen3::Eigen)
