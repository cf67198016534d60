sunfleet_test(test_camera SOURCES test_camera.cpp test_spec.cpp DEPS sunfleet::camera)
