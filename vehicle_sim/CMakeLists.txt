add_subdirectory(renderer)

sunfleet_program(sunfleet-tune SOURCES tune_main.cpp tune_study.cpp
  DEPS sunfleet::tune sunfleet::flight sunfleet::plot sunfleet::log sunfleet::install sunfleet::cli CLI11::CLI11)

# The vehicle's algorithms, free of DDS: geofence, plan validation, battery, mission executor,
# the simulated vehicle that steps them, capture triggering, navigation error, camera parameters.
sunfleet_library(vehicle
  SOURCES
    src/geofence.cpp
    src/plan_validator.cpp
    src/battery.cpp
    src/mission.cpp
    src/vehicle_sim.cpp
    src/capture_trigger.cpp
    src/navigation_error.cpp
    src/camera_config.cpp
    src/pacer.cpp
    src/frame_encoding.cpp
  DEPS sunfleet::fleet sunfleet::flight sunfleet::field sunfleet::route sunfleet::camera sunfleet::renderer Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS sunfleet::log sunfleet::install sunfleet::bounded_json)

# The vehicle's DDS shell: VehicleSim behind the topics, the camera thread that renders and
# publishes its frames.
sunfleet_library(vehicle_node
  SOURCES src/vehicle_node.cpp
  DEPS sunfleet::vehicle sunfleet::renderer sunfleet::dds
  PRIVATE_DEPS sunfleet::log)

# One drone as one process: the command line and the wall clock around the node.
sunfleet_program(sunfleet-vehicle SOURCES vehicle_main.cpp
  DEPS sunfleet::vehicle_node sunfleet::vehicle sunfleet::renderer sunfleet::field sunfleet::dds sunfleet::log
    sunfleet::install sunfleet::process sunfleet::cli CLI11::CLI11)
