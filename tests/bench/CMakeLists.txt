# Benchmarks are programs, not ctest cases: `./scripts/run bench` runs them.
add_executable(bench_flight bench_flight.cpp)
target_link_libraries(bench_flight PRIVATE sunfleet_warnings sunfleet::flight sunfleet::tune benchmark::benchmark)
target_compile_definitions(bench_flight PRIVATE SUNFLEET_SHARE_DIR="${SUNFLEET_SHARE_DIR}")
add_executable(bench_field bench_field.cpp)
target_link_libraries(bench_field PRIVATE sunfleet_warnings sunfleet::field benchmark::benchmark)

# DDS latency, station ingest and camera frames; compares the DDS layer with raw Fast DDS, the
# one program besides common/dds allowed to use Fast DDS directly (as the baseline).
add_executable(bench_dds bench_dds.cpp)
target_include_directories(bench_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_link_libraries(bench_dds PRIVATE sunfleet_warnings sunfleet::dds sunfleet::station sunfleet::process
  benchmark::benchmark)

# Report store inserts: batched transactions against a plain SQLite autocommit loop (the
# baseline, on raw sqlite3).
find_package(SQLite3 REQUIRED)
add_executable(bench_report_store bench_report_store.cpp)
target_link_libraries(bench_report_store PRIVATE sunfleet_warnings sunfleet::report_store SQLite::SQLite3
  benchmark::benchmark)

# Planning a 100 MW field for 10 drones against the sweep alone; default-field mission times.
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE sunfleet_warnings sunfleet::planner sunfleet::field benchmark::benchmark)
target_compile_definitions(bench_planner PRIVATE SUNFLEET_SHARE_DIR="${SUNFLEET_SHARE_DIR}")

# The GUI's map with 10 000 panels and 50 drones at 50 Hz: frames per second of a repaint against
# the empty map, and the GUI thread's event-loop latency against an idle window.
if(SUNFLEET_GUI)
  add_executable(bench_gui bench_gui.cpp)
  target_link_libraries(bench_gui PRIVATE sunfleet_warnings sunfleet::gui sunfleet::log benchmark::benchmark)
  # Seeking in the replay of a one-hour, 10-drone recording (written once into the build folder)
  # against reading the file alone and the empty map's redraw.
  add_executable(bench_replay_gui bench_replay_gui.cpp)
  target_link_libraries(bench_replay_gui PRIVATE sunfleet_warnings sunfleet::gui sunfleet::recording sunfleet::replay
    sunfleet::field opencv::opencv benchmark::benchmark)
  target_compile_definitions(bench_replay_gui PRIVATE SUNFLEET_BENCH_DATA_DIR="${CMAKE_BINARY_DIR}/bench-data")
endif()

# The synthetic camera and the detector, frames per second on one core, against a ray-per-pixel
# renderer and JPEG decoding (the baselines) in the same run.
add_executable(bench_vision bench_vision.cpp)
target_link_libraries(bench_vision PRIVATE sunfleet_warnings sunfleet::renderer sunfleet::detector sunfleet::field
  sunfleet::camera benchmark::benchmark)
# Before the timings: the detector's per class table on the development and held-out families and
# its reliability curve, from the test's evaluation (tests/detector/evaluation.hpp).
target_include_directories(bench_vision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../detector ${CMAKE_CURRENT_SOURCE_DIR}/../renderer)
target_compile_definitions(bench_vision PRIVATE SUNFLEET_ARTIFACT_DIR="${SUNFLEET_ARTIFACT_DIR}")

# The station's ingest of camera frames (decode, detect, geolocate, merge, store) against
# decoding alone (the baseline), frames per second on one core.
add_executable(bench_inspection bench_inspection.cpp)
target_link_libraries(bench_inspection PRIVATE sunfleet_warnings sunfleet::inspection sunfleet::renderer
  sunfleet::detector sunfleet::field benchmark::benchmark)

# Recording and replay: the recording Writer against a plain SQLite insert loop, a live 100-drone
# fleet into a sunfleet-replay record process, play --speed max against reading the file, seeks
# in a one-hour recording.
add_executable(bench_replay bench_replay.cpp)
target_include_directories(bench_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_link_libraries(bench_replay PRIVATE sunfleet_warnings sunfleet::replay sunfleet::recording sunfleet::dds
  sunfleet::process SQLite::SQLite3 nlohmann_json::nlohmann_json benchmark::benchmark)
add_dependencies(bench_replay sunfleet-replay)

# DDS-Security against plain DDS in the same run: telemetry latency and station ingest.
add_executable(bench_security bench_security.cpp)
target_include_directories(bench_security PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_link_libraries(bench_security PRIVATE sunfleet_warnings sunfleet::dds sunfleet::station sunfleet::process
  benchmark::benchmark)
target_compile_definitions(bench_security PRIVATE SUNFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
