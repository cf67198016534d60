# The only library that touches Fast DDS: participants from XML profiles, typed writers / readers.
sunfleet_library(dds
  SOURCES
    src/participant.cpp
    src/endpoints.cpp
    src/type_support.cpp
    src/raw.cpp
    src/cdr.cpp
    src/contract.cpp
  DEPS sunfleet::msgs sunfleet::fleet
  PRIVATE_DEPS sunfleet::log sunfleet::install)

sunfleet_share(dds_profiles FILES profiles/sunfleet_qos.xml)
add_dependencies(sunfleet_dds dds_profiles)
