# One mission as the station flies it, for every front end (sunfleet-station mission, the GUI):
# planning from one setup, the store's record, the in-process inspection, the runner, the
# recording and the exports. No Qt.
sunfleet_library(session
  SOURCES src/setup.cpp src/session.cpp
  DEPS sunfleet::mission sunfleet::inspection_node sunfleet::planner sunfleet::station_node sunfleet::report_store
    sunfleet::field nlohmann_json::nlohmann_json
  PRIVATE_DEPS sunfleet::replay sunfleet::camera sunfleet::log)
