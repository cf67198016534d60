# Benchmarks are programs, not ctest cases: `./scripts/run bench` runs them.
add_executable(bench_flight bench_flight.cpp)
target_link_libraries(bench_flight PRIVATE sunfleet_warnings sunfleet::flight sunfleet::tune benchmark::benchmark)
target_compile_definitions(bench_flight PRIVATE SUNFLEET_SHARE_DIR="${SUNFLEET_SHARE_DIR}")
