# Starting and stopping child processes: the vehicles and stations of multi-process tests.
sunfleet_library(process SOURCES src/child.cpp)
