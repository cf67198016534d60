sunfleet_library(log
  SOURCES src/log.cpp src/progress.cpp src/share.cpp
  DEPS spdlog::spdlog fmt::fmt)
