# Where the running program is installed and where its shipped data lies: the one place that
# asks the system for the program's path (logging, DDS profiles, spawned children all need it).
sunfleet_library(install SOURCES src/paths.cpp)
