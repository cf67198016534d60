sunfleet_program(sunfleet-tune SOURCES tune_main.cpp
  DEPS sunfleet::tune sunfleet::flight sunfleet::plot sunfleet::log CLI11::CLI11)
