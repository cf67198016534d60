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
