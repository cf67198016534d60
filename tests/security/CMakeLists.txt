# DDS-Security: the fleet PKI of scripts/fleet-pki, refusals with real vehicle processes, and a
# whole secure mission against the plain one.
sunfleet_test(test_security SOURCES ../harness/fleet_fixture.cpp test_security.cpp
  DEPS sunfleet::process sunfleet::station_node sunfleet::dds sunfleet::field sunfleet::report_store sunfleet::recording
    nlohmann_json::nlohmann_json
  TIMEOUT 400 LABELS security SERIAL)
target_include_directories(test_security PRIVATE ../harness)
target_compile_definitions(test_security PRIVATE SUNFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_security sunfleet-station sunfleet-vehicle sunfleet-replay)
