# Starting and stopping child processes (the vehicles and stations of multi-process tests, spawned
# fleets), and a program's own stop on SIGINT / SIGTERM.
sunfleet_library(process SOURCES src/child.cpp src/stop_signal.cpp PRIVATE_DEPS sunfleet::install)
