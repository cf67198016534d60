# sunfleet-gui, the operator's window on the fleet: widgets over the station core (StationNode,
# FleetRegistry, ReportStore, the planner, the mission runner, the inspection, the launcher), which
# it polls from the GUI thread at fixed rates so that no DDS callback ever touches a widget; and the
# replay of a mission recording read straight from its file into the same views. The library holds
# every widget, for the tests and the benchmark.
set(CMAKE_AUTOMOC ON)
sunfleet_library(gui
  SOURCES
    include/sunfleet/gui/fleet_history.hpp src/fleet_history.cpp
    include/sunfleet/gui/fleet_poller.hpp src/fleet_poller.cpp
    include/sunfleet/gui/fleet_table.hpp src/fleet_table.cpp
    include/sunfleet/gui/map_widget.hpp src/map_widget.cpp
    include/sunfleet/gui/report_source.hpp src/report_source.cpp
    include/sunfleet/gui/anomaly_panel.hpp src/anomaly_panel.cpp
    include/sunfleet/gui/plots.hpp src/plots.cpp
    include/sunfleet/gui/mission_run.hpp src/mission_run.cpp
    include/sunfleet/gui/recording_timeline.hpp src/recording_timeline.cpp
    include/sunfleet/gui/replay_bar.hpp src/replay_bar.cpp
    include/sunfleet/gui/mission_panel.hpp src/mission_panel.cpp
    include/sunfleet/gui/camera_view.hpp src/camera_view.cpp
    include/sunfleet/gui/vehicles_panel.hpp src/vehicles_panel.cpp
    include/sunfleet/gui/main_window.hpp src/main_window.cpp
    include/sunfleet/gui/style.hpp src/style.cpp
  DEPS sunfleet::station_node sunfleet::report_store sunfleet::field sunfleet::camera sunfleet::process
    sunfleet::launcher sunfleet::planner sunfleet::mission sunfleet::session sunfleet::inspection_node sunfleet::detector
    sunfleet::recording sunfleet::replay sunfleet::reprocess
    opencv::opencv Qt6::Core Qt6::Gui Qt6::Widgets Qt6::Charts Eigen3::Eigen
  PRIVATE_DEPS sunfleet::log sunfleet::install sunfleet::dds sunfleet::plot nlohmann_json::nlohmann_json)

sunfleet_program(sunfleet-gui SOURCES app/main.cpp
  DEPS sunfleet::gui sunfleet::field sunfleet::log sunfleet::dds sunfleet::process sunfleet::cli CLI11::CLI11 Qt6::Widgets)
# Spawned drones are the sunfleet-vehicle next to the GUI's own binary.
add_dependencies(sunfleet-gui sunfleet-vehicle)
