# A second DDS vendor: Eclipse Cyclone DDS (Debian's cyclonedds-dev and cyclonedds-tools), with
# C types that Cyclone's idlc generates at build time from the one contract idl/sunfleet.idl.
enable_language(C)
find_package(CycloneDDS 0.10 REQUIRED)

# Final extensibility, as fastddsgen 2.9 generates (plain CDR, no XTypes headers on the wire).
idlc_generate(TARGET sunfleet_cyclone_idl FILES ${PROJECT_SOURCE_DIR}/idl/sunfleet.idl
  DEFAULT_EXTENSIBILITY final)
# Generated code is not ours: compiled once here without the project's warnings (the generated
# sources are interface sources of sunfleet_cyclone_idl, so it is linked privately), its header
# SYSTEM for the follower.
add_library(sunfleet_cyclone_msgs STATIC)
target_link_libraries(sunfleet_cyclone_msgs PRIVATE sunfleet_cyclone_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(sunfleet_cyclone_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(sunfleet_cyclone_msgs PRIVATE -w)

sunfleet_program(sunfleet-cyclone-follower SOURCES cyclone_follower.c DEPS sunfleet_cyclone_msgs)
set_target_properties(sunfleet-cyclone-follower PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)

sunfleet_test(test_cyclone_interop SOURCES test_cyclone_interop.cpp
  DEPS sunfleet::process TIMEOUT 60 LABELS dds)
add_dependencies(test_cyclone_interop sunfleet-vehicle sunfleet-cyclone-follower)
