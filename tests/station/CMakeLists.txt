# The station's algorithms with a fake clock, and its DDS shell against in-process DDS vehicles.
sunfleet_test(test_station
  SOURCES test_fleet.cpp test_dispatcher.cpp test_commands.cpp test_plan.cpp
  DEPS sunfleet::station
  TIMEOUT 60 LABELS station threads)

sunfleet_test(test_station_node SOURCES test_station_node.cpp
  DEPS sunfleet::station_node sunfleet::dds
  TIMEOUT 120 LABELS station threads)

sunfleet_test(test_field_cli SOURCES test_field_cli.cpp
  DEPS sunfleet::process nlohmann_json::nlohmann_json
  TIMEOUT 60 LABELS station)
add_dependencies(test_field_cli sunfleet-station)

find_package(SQLite3 REQUIRED)

# sunfleet-station inspect (camera frames over DDS into a store) and score, as processes.
sunfleet_test(test_inspect_cli SOURCES test_inspect_cli.cpp
  DEPS sunfleet::process sunfleet::dds sunfleet::camera sunfleet::field sunfleet::report_store sunfleet::session
    opencv::opencv nlohmann_json::nlohmann_json SQLite::SQLite3 fmt::fmt
  TIMEOUT 120 LABELS station)
add_dependencies(test_inspect_cli sunfleet-station)
