# A vehicle stand-in that test_dds starts and SIGKILLs.
sunfleet_program(dds_liveliness_peer SOURCES liveliness_peer.cpp DEPS sunfleet::dds)

sunfleet_test(test_dds SOURCES test_dds.cpp DEPS sunfleet::dds TIMEOUT 60 LABELS dds threads)
add_dependencies(test_dds dds_liveliness_peer)

# The LAN profile between two network namespaces (root only): a real vehicle in one, the probe in
# the other.
sunfleet_program(dds_lan_probe SOURCES lan_probe.cpp DEPS sunfleet::dds)
sunfleet_test(test_lan SOURCES test_lan.cpp DEPS sunfleet::process TIMEOUT 60 LABELS dds)
target_compile_definitions(test_lan PRIVATE
  SUNFLEET_VEHICLE_BIN="$<TARGET_FILE:sunfleet-vehicle>"
  SUNFLEET_LAN_PROBE_BIN="$<TARGET_FILE:dds_lan_probe>")
add_dependencies(test_lan sunfleet-vehicle dds_lan_probe)

# Raw-CDR endpoints (recording and replay) against the typed ones.
sunfleet_test(test_dds_raw SOURCES test_raw.cpp DEPS sunfleet::dds TIMEOUT 60 LABELS dds threads)

# A mission across two network namespaces found through the Fast DDS Discovery Server (root only):
# the server and the station in one, the drones in the other.
sunfleet_test(test_discovery_server SOURCES test_discovery_server.cpp
  DEPS sunfleet::process sunfleet::field sunfleet::planner TIMEOUT 200 LABELS dds SERIAL)
target_compile_definitions(test_discovery_server PRIVATE
  SUNFLEET_VEHICLE_BIN="$<TARGET_FILE:sunfleet-vehicle>"
  SUNFLEET_STATION_BIN="$<TARGET_FILE:sunfleet-station>")
add_dependencies(test_discovery_server sunfleet-vehicle sunfleet-station)
