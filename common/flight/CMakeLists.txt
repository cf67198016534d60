sunfleet_library(flight
  SOURCES
    src/params.cpp
    src/model.cpp
    src/disturbance.cpp
    src/trajectory.cpp
    src/metrics.cpp
    src/reference_filter.cpp
    src/sliding_mode.cpp
    src/pid.cpp
    src/gains.cpp
    src/simulation.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS sunfleet::log sunfleet::bounded_json)

sunfleet_share(flight_data FILES
  data/default_params.json
  data/gains_ntsmc.json
  data/gains_smc.json
  data/gains_pid.json
  data/gains_pid_hand.json
  data/gains_ntsmc_realistic.json
  data/gains_smc_realistic.json
  data/gains_pid_realistic.json
  data/paper_table1.json)
add_dependencies(sunfleet_flight flight_data)
