# A vehicle stand-in that test_dds starts and SIGKILLs.
sunfleet_program(dds_liveliness_peer SOURCES liveliness_peer.cpp DEPS sunfleet::dds)

sunfleet_test(test_dds SOURCES test_dds.cpp DEPS sunfleet::dds TIMEOUT 60 LABELS dds)
add_dependencies(test_dds dds_liveliness_peer)
