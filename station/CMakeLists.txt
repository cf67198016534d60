add_subdirectory(report_store)
add_subdirectory(detector)
add_subdirectory(planner)
add_subdirectory(launcher)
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

sunfleet_program(sunfleet-station SOURCES app/main.cpp app/output.cpp app/field_command.cpp app/inspect_command.cpp
  DEPS sunfleet::station sunfleet::field sunfleet::dds sunfleet::log sunfleet::inspection CLI11::CLI11 nlohmann_json::nlohmann_json)
add_subdirectory(inspection)
# sunfleet-station spawn (and mission --spawn): fleets of vehicle processes.
target_sources(sunfleet-station PRIVATE app/spawn_command.cpp)
target_link_libraries(sunfleet-station PRIVATE sunfleet::launcher)
add_subdirectory(mission)
# sunfleet-station mission: plan, fly with recovery, inspect, export.
target_sources(sunfleet-station PRIVATE app/mission_command.cpp)
target_link_libraries(sunfleet-station PRIVATE sunfleet::mission sunfleet::planner sunfleet::report_store)
