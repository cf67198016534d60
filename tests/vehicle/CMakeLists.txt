sunfleet_test(test_vehicle
  SOURCES test_geofence.cpp test_plan_validator.cpp test_battery.cpp test_mission.cpp
    test_capture_trigger.cpp test_camera_config.cpp test_shell_parts.cpp
  DEPS sunfleet::vehicle sunfleet::log)

# The real sunfleet-vehicle process on a random domain, seen through the DDS layer.
sunfleet_test(test_vehicle_process SOURCES test_vehicle_process.cpp
  DEPS sunfleet::dds TIMEOUT 60 LABELS dds)
target_compile_definitions(test_vehicle_process PRIVATE
  SUNFLEET_VEHICLE_BIN="$<TARGET_FILE:sunfleet-vehicle>")
add_dependencies(test_vehicle_process sunfleet-vehicle)

# The vehicle process's camera over the shipped field and truth, seen through the DDS layer.
sunfleet_test(test_vehicle_camera SOURCES test_vehicle_camera.cpp
  DEPS sunfleet::dds sunfleet::process opencv::opencv TIMEOUT 90 LABELS dds)
target_compile_definitions(test_vehicle_camera PRIVATE
  SUNFLEET_VEHICLE_BIN="$<TARGET_FILE:sunfleet-vehicle>")
add_dependencies(test_vehicle_camera sunfleet-vehicle)

# The vehicle's DDS shell in this process, against a station's readers and writers.
sunfleet_test(test_vehicle_node SOURCES test_vehicle_node.cpp
  DEPS sunfleet::vehicle_node sunfleet::log TIMEOUT 60 LABELS dds)
