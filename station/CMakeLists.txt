add_subdirectory(report_store)
add_subdirectory(detector)
add_subdirectory(planner)
add_subdirectory(launcher)
# The station core, free of DDS: fleet registry, dispatcher, commands, waypoint files, the checks
# of telemetry samples, and FleetLink, what a mission needs of the link to the fleet.
sunfleet_library(station
  SOURCES
    src/fleet.cpp
    src/plan.cpp
    src/dispatcher.cpp
    src/commands.cpp
    src/sample_checks.cpp
  DEPS Eigen3::Eigen sunfleet::fleet
  PRIVATE_DEPS sunfleet::log sunfleet::bounded_json nlohmann_json::nlohmann_json fmt::fmt)
# Its one DDS shell: StationNode (the FleetLink on DDS) and the Telemetry samples as the core
# sees them.
sunfleet_library(station_node
  SOURCES src/from_msg.cpp src/station_node.cpp
  DEPS sunfleet::station sunfleet::dds
  PRIVATE_DEPS sunfleet::log)
add_subdirectory(inspection)
add_subdirectory(mission)
add_subdirectory(replay)
add_subdirectory(session)
add_subdirectory(reprocess)

# sunfleet-station, the headless command line: status, fly, command, field, inspect, score, spawn,
# mission.
sunfleet_program(sunfleet-station
  SOURCES
    app/main.cpp
    app/output.cpp
    app/field_command.cpp
    app/inspect_command.cpp
    app/spawn_command.cpp
    app/mission_command.cpp
  DEPS sunfleet::station_node sunfleet::field sunfleet::dds sunfleet::log sunfleet::install sunfleet::inspection_node sunfleet::launcher
    sunfleet::mission sunfleet::session sunfleet::planner sunfleet::report_store sunfleet::process sunfleet::cli CLI11::CLI11
    nlohmann_json::nlohmann_json)
