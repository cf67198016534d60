sunfleet_library(plot
  SOURCES src/plot.cpp src/titles.cpp
  PRIVATE_DEPS Qt6::Gui Qt6::Widgets Qt6::Charts Eigen3::Eigen sunfleet::log)
