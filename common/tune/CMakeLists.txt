sunfleet_library(tune
  SOURCES src/pso.cpp src/cost.cpp src/study.cpp
  DEPS sunfleet::flight Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS sunfleet::log sunfleet::bounded_json)
