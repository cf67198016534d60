# The station's report store: missions, vehicles, anomaly reports with their sightings and
# thumbnails, panel coverage and mission plans in one SQLite file (WAL), and its exports
# (CSV, GeoJSON in WGS84, a self-contained HTML summary page; OpenCV colours its thermal crops).
# Debian's GeographicLib ships a pkg-config file but no CMake package config; GLOBAL so the
# tests can check the exports against GeographicLib's geodesics too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GeographicLib REQUIRED IMPORTED_TARGET GLOBAL geographiclib)

sunfleet_library(report_store
  SOURCES
    src/schema.cpp
    src/report_store.cpp
    src/export.cpp
    src/html.cpp
  DEPS sunfleet::field sunfleet::sqlite Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::GeographicLib sunfleet::log fmt::fmt opencv::opencv)
