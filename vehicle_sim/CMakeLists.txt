sunfleet_program(sunfleet-tune SOURCES tune_main.cpp
  DEPS sunfleet::tune sunfleet::flight sunfleet::plot sunfleet::log CLI11::CLI11)

# The vehicle's algorithms, free of DDS: geofence, plan validation, battery, mission executor
# and the simulated vehicle that steps them.
sunfleet_library(vehicle
  SOURCES
    src/geofence.cpp
    src/plan_validator.cpp
    src/battery.cpp
    src/mission.cpp
    src/vehicle_sim.cpp
  DEPS sunfleet::flight Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS sunfleet::field sunfleet::log)

# One drone as one process: VehicleSim behind the DDS topics.
sunfleet_program(sunfleet-vehicle SOURCES vehicle_main.cpp
  DEPS sunfleet::vehicle sunfleet::dds sunfleet::log CLI11::CLI11)
