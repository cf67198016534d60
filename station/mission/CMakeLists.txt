# Fleet missions: which lines each drone flies, the coverage the frames reached, re-plans when a
# drone drops out (pure, mission.hpp), and the shell that carries them out over StationNode and
# the station database (runner.hpp).
sunfleet_library(mission
  SOURCES src/mission.cpp src/record.cpp src/runner.cpp
  DEPS sunfleet::planner sunfleet::station sunfleet::report_store sunfleet::field Eigen3::Eigen
    nlohmann_json::nlohmann_json
  PRIVATE_DEPS sunfleet::log)
