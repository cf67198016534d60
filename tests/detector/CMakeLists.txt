# The detector on frames the real renderer draws of generated fields with known anomalies.
sunfleet_test(test_detector SOURCES test_detector.cpp test_delta_t.cpp
  DEPS sunfleet::detector sunfleet::detector_evaluation)
target_include_directories(test_detector PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../renderer)
