# A second DDS vendor following the fleet: Eclipse Cyclone DDS (Debian's cyclonedds-dev) reads a
# real sunfleet-vehicle's telemetry on loopback and must see it leave cleanly. Built only where
# Cyclone DDS is installed.
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found: the interop test is not built (apt-get install cyclonedds-dev)")
  return()
endif()
enable_language(C)
idlc_generate(TARGET sunfleet_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/sunfleet.idl
  DEFAULT_EXTENSIBILITY final)
add_executable(cyclone_follow cyclone_follow.c)
target_link_libraries(cyclone_follow PRIVATE sunfleet_cyclone_types CycloneDDS::ddsc)

sunfleet_test(test_cyclone SOURCES test_cyclone.cpp DEPS sunfleet::process TIMEOUT 60 LABELS dds)
target_compile_definitions(test_cyclone PRIVATE
  SUNFLEET_VEHICLE_BIN="$<TARGET_FILE:sunfleet-vehicle>"
  SUNFLEET_CYCLONE_FOLLOW_BIN="$<TARGET_FILE:cyclone_follow>")
add_dependencies(test_cyclone sunfleet-vehicle cyclone_follow)
