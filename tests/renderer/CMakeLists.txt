sunfleet_test(test_renderer SOURCES test_renderer.cpp DEPS sunfleet::renderer sunfleet::detector_evaluation)
