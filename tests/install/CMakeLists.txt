# The running program's path and the shipped-data lookup.
sunfleet_test(test_install SOURCES test_paths.cpp DEPS sunfleet::install)
add_dependencies(test_install camera_data)
