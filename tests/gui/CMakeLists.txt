# The GUI with real widgets (offscreen; one test in a real X11 window under Xvfb), real
# sunfleet-vehicle processes on a random DDS domain and real SQLite station databases. SERIAL: a
# mission flown from the panel at several times real time misses its waits on a loaded machine.
find_package(Qt6 REQUIRED COMPONENTS Test)
sunfleet_test(test_gui
  SOURCES gui_fixture.cpp test_models.cpp test_fleet_gui.cpp test_anomalies_gui.cpp test_window_gui.cpp
    test_replay_gui.cpp test_gui_process.cpp
  DEPS sunfleet::gui sunfleet::report_store sunfleet::field sunfleet::process sunfleet::log sunfleet::install sunfleet::planner
    sunfleet::mission sunfleet::launcher sunfleet::recording sunfleet::replay Qt6::Test Qt6::Widgets
    nlohmann_json::nlohmann_json fastcdr
  TIMEOUT 90 LABELS gui SERIAL)
# The vehicles the GUI spawns are the sunfleet-vehicle next to the test in build/bin; one test runs
# sunfleet-gui itself.
add_dependencies(test_gui sunfleet-vehicle sunfleet-gui)
