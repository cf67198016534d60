# The report store on real SQLite files in a temporary folder; raw sqlite3 builds the files an
# older or newer sunfleet would have left, GeographicLib's geodesics check the GeoJSON, OpenCV
# makes and reads the thermal crops.
find_package(SQLite3 REQUIRED)
sunfleet_test(test_report_store
  SOURCES test_store.cpp test_errors.cpp test_export.cpp
  DEPS sunfleet::report_store SQLite::SQLite3 PkgConfig::GeographicLib GTest::gmock opencv::opencv
  TIMEOUT 60 LABELS report_store)
