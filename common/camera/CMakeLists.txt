# The downward camera's geometry: intrinsics, mount, rays, projection, footprints and ground
# resolution, shared by the renderer, the geolocation and the planner.
sunfleet_library(camera
  SOURCES src/camera.cpp src/view.cpp
  DEPS sunfleet::field Eigen3::Eigen)
