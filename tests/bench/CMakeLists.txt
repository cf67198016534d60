# Benchmarks are programs, not timed tests: `./scripts/run bench` runs them in full. Each one
# also gets a ctest case `bench_smoke.<name>` (label bench-smoke) that runs every benchmark of
# it once, so that a benchmark that no longer runs fails CI instead of rotting unseen.
#
# sunfleet_benchmark(NAME SOURCES ... DEPS ... [SMOKE_ARGS ...]): SMOKE_ARGS narrow the smoke run
# where a benchmark's own size is minutes even at one iteration.
function(sunfleet_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;SMOKE_ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE sunfleet_warnings benchmark::benchmark ${ARG_DEPS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
  target_compile_definitions(${name} PRIVATE SUNFLEET_SHARE_DIR="${SUNFLEET_SHARE_DIR}"
    SUNFLEET_ARTIFACT_DIR="${SUNFLEET_ARTIFACT_DIR}")
  add_test(NAME bench_smoke.${name} COMMAND ${name} --benchmark_min_time=0 ${ARG_SMOKE_ARGS})
  math(EXPR timeout "240 * ${SUNFLEET_TEST_TIME_SCALE}")
  set_tests_properties(bench_smoke.${name} PROPERTIES LABELS bench-smoke TIMEOUT ${timeout}
    ENVIRONMENT QT_QPA_PLATFORM=offscreen)
endfunction()

find_package(SQLite3 REQUIRED)

# The closed-loop step against the plain RK4 model step; the paper's PSO protocol's wall time.
# Under a sanitizer the smoke run keeps only the 2-thread protocol and Monte-Carlo: the 1-thread
# ones run the same code without the threads, and took 660 s of the ASan suite's 1400.
set(flight_smoke_skip "BM_PaperProtocol/iterations:100|BM_MonteCarlo/threads:1")
if(SUNFLEET_SANITIZE)
  string(APPEND flight_smoke_skip "|BM_PaperProtocol/iterations:10/threads:1")
endif()
sunfleet_benchmark(bench_flight SOURCES bench_flight.cpp DEPS sunfleet::flight sunfleet::tune
  SMOKE_ARGS "--benchmark_filter=-(${flight_smoke_skip})")
sunfleet_benchmark(bench_field SOURCES bench_field.cpp DEPS sunfleet::field)

# DDS latency, station ingest and camera frames; compares the DDS layer with raw Fast DDS, the
# one program besides common/dds allowed to use Fast DDS directly (as the baseline).
sunfleet_benchmark(bench_dds SOURCES bench_dds.cpp DEPS sunfleet::dds sunfleet::station_node sunfleet::process sunfleet::install)

# Report store inserts: batched transactions against a plain SQLite autocommit loop (the
# baseline, on raw sqlite3); inserts and the summary page with thermal crops against without.
sunfleet_benchmark(bench_report_store SOURCES bench_report_store.cpp
  DEPS sunfleet::report_store SQLite::SQLite3 opencv::opencv)

# Planning a 100 MW field for 10 drones against the sweep alone; default-field mission times.
sunfleet_benchmark(bench_planner SOURCES bench_planner.cpp DEPS sunfleet::planner sunfleet::field)

# The GUI's map with 10 000 panels and 50 drones at 50 Hz: frames per second of a repaint against
# the empty map, and the GUI thread's event-loop latency against an idle window.
if(SUNFLEET_GUI)
  sunfleet_benchmark(bench_gui SOURCES bench_gui.cpp DEPS sunfleet::gui sunfleet::log sunfleet::install)
  # Seeking in the replay of a one-hour, 10-drone recording (written once into the build folder)
  # against reading the file alone and the empty map's redraw.
  sunfleet_benchmark(bench_replay_gui SOURCES bench_replay_gui.cpp
    DEPS sunfleet::gui sunfleet::recording sunfleet::replay sunfleet::field opencv::opencv
    SMOKE_ARGS --hours=0.02)
  target_compile_definitions(bench_replay_gui PRIVATE SUNFLEET_BENCH_DATA_DIR="${CMAKE_BINARY_DIR}/bench-data")
endif()

# The synthetic camera and the detector, frames per second on one core, against a ray-per-pixel
# renderer and JPEG decoding (the baselines) in the same run. Before the timings: the detector's
# per class table on the development and held-out families and its reliability curve, from the
# detector's evaluation (sunfleet/detector/evaluation.hpp).
sunfleet_benchmark(bench_vision SOURCES bench_vision.cpp DEPS sunfleet::detector sunfleet::detector_evaluation)

# The station's ingest of camera frames (decode, detect, geolocate, merge, store) against
# decoding alone (the baseline), frames per second on one core.
sunfleet_benchmark(bench_inspection SOURCES bench_inspection.cpp
  DEPS sunfleet::inspection_node sunfleet::renderer sunfleet::detector sunfleet::field)

# Recording and replay: the recording Writer against a plain SQLite insert loop, a live 100-drone
# fleet into a sunfleet-replay record process, play --speed max against reading the file, seeks
# in a one-hour recording.
# The smoke run leaves out the live fleet (a process for 5 s) and the one-hour recording.
sunfleet_benchmark(bench_replay SOURCES bench_replay.cpp
  DEPS sunfleet::replay sunfleet::recording sunfleet::dds sunfleet::process SQLite::SQLite3 nlohmann_json::nlohmann_json
  SMOKE_ARGS "--benchmark_filter=-(Seek|Recorder_LiveFleet)")
add_dependencies(bench_replay sunfleet-replay)

# Fault handling: bounded JSON parsing against nlohmann's parse, registry ingest with duplicate-id
# tracking against without.
sunfleet_benchmark(bench_faults SOURCES bench_faults.cpp DEPS sunfleet::bounded_json sunfleet::field sunfleet::station)

# DDS-Security against plain DDS in the same run: telemetry latency and station ingest.
# The smoke run flies the 10-drone ingest only: secure handshakes are the slow part.
sunfleet_benchmark(bench_security SOURCES bench_security.cpp DEPS sunfleet::dds sunfleet::station_node sunfleet::process sunfleet::install
  SMOKE_ARGS --benchmark_filter=StationIngest/drones:10/)
target_compile_definitions(bench_security PRIVATE SUNFLEET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# How many vehicle processes fly at real time with the station and the GUI attached: CPU per
# vehicle against a lone vehicle's, telemetry lost, silences and the sim-to-wall rate per fleet
# size. The smoke run measures the lone vehicle for 2 s.
if(SUNFLEET_GUI)
  sunfleet_benchmark(bench_fleet_scale SOURCES bench_fleet_scale.cpp
    DEPS sunfleet::dds sunfleet::recording sunfleet::process nlohmann_json::nlohmann_json
    SMOKE_ARGS "--benchmark_filter=BM_FleetAtRealTime/drones:1/" --window=2)
  add_dependencies(bench_fleet_scale sunfleet-station sunfleet-vehicle sunfleet-gui)
endif()
