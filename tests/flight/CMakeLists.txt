sunfleet_test(test_model SOURCES test_model.cpp test_params.cpp test_disturbance.cpp
  DEPS sunfleet::flight)
sunfleet_test(test_trajectory SOURCES test_trajectory.cpp test_metrics.cpp
  DEPS sunfleet::flight)
sunfleet_test(test_controllers SOURCES test_controllers.cpp test_gains.cpp test_robustness.cpp
  DEPS sunfleet::flight TIMEOUT 300)
