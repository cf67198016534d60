sunfleet_library(log
  SOURCES src/log.cpp src/progress.cpp
  DEPS spdlog::spdlog fmt::fmt)
