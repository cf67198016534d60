# The downward camera's geometry: intrinsics, mount, rays, projection, footprints and ground
# resolution, shared by the renderer, the geolocation and the planner; and the physical camera of
# a drone with the reader of its file, shared by the station and the vehicle.
sunfleet_library(camera
  SOURCES src/camera.cpp src/view.cpp src/spec.cpp
  DEPS sunfleet::field Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS sunfleet::bounded_json)

# The shipped camera of every drone (spec.hpp and vehicle/camera_config.hpp describe the file).
sunfleet_share(camera_data FILES data/default_camera.json)
add_dependencies(sunfleet_camera camera_data)
