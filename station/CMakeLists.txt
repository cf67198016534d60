add_subdirectory(report_store)
# The station core (fleet registry, dispatcher, commands, waypoint files) with its one DDS shell,
# StationNode, and sunfleet-station, its headless command line.
sunfleet_library(station
  SOURCES
    src/fleet.cpp
    src/plan.cpp
    src/dispatcher.cpp
    src/commands.cpp
    src/station_node.cpp
  DEPS Eigen3::Eigen
  PRIVATE_DEPS sunfleet::dds sunfleet::log nlohmann_json::nlohmann_json)

sunfleet_program(sunfleet-station SOURCES app/main.cpp app/output.cpp app/field_command.cpp
  DEPS sunfleet::station sunfleet::field sunfleet::dds sunfleet::log CLI11::CLI11 nlohmann_json::nlohmann_json)
