# A thin C++ face on the sqlite3 C API, shared by the station database and the recording format.
find_package(SQLite3 3.38 REQUIRED)
sunfleet_library(sqlite
  SOURCES src/sqlite.cpp src/schema.cpp
  DEPS SQLite::SQLite3
  PRIVATE_DEPS fmt::fmt)
