# The recording format on real SQLite files; raw sqlite3 damages and forges files.
find_package(SQLite3 REQUIRED)
sunfleet_test(test_recording SOURCES test_recording.cpp DEPS sunfleet::recording SQLite::SQLite3 TIMEOUT 60
  LABELS recording threads)
