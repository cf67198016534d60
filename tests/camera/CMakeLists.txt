sunfleet_test(test_camera SOURCES test_camera.cpp DEPS sunfleet::camera)
