# The recording format: DDS samples (serialized, as they travelled) in one SQLite file, with a
# threaded Writer and a Reader that seeks by time and reads damaged files as far as they go.
sunfleet_library(recording
  SOURCES
    src/schema.cpp
    src/metadata.cpp
    src/writer.cpp
    src/reader.cpp
  PRIVATE_DEPS sunfleet::sqlite sunfleet::log fmt::fmt nlohmann_json::nlohmann_json)
