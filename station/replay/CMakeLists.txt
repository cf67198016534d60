# Record and replay over DDS: the Recorder (raw-CDR readers into a recording file) and the Player
# (a recording republished with its timing), plus decoding recorded samples into message types.
sunfleet_library(replay
  SOURCES
    src/recorder.cpp
    src/playback_clock.cpp
    src/player.cpp
    src/decode.cpp
    src/mcap_export.cpp
  DEPS sunfleet::recording sunfleet::dds
  PRIVATE_DEPS sunfleet::mcap sunfleet::log fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(sunfleet_replay PRIVATE SUNFLEET_VERSION="${PROJECT_VERSION}")

# sunfleet-replay: record, info, play, reprocess, export.
sunfleet_program(sunfleet-replay
  SOURCES app/main.cpp app/keyboard.cpp app/reprocess_command.cpp app/export_command.cpp
  DEPS sunfleet::replay sunfleet::reprocess sunfleet::recording sunfleet::dds sunfleet::field sunfleet::report_store
    sunfleet::inspection sunfleet::process sunfleet::cli sunfleet::log CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(sunfleet-replay PRIVATE ${CMAKE_SOURCE_DIR}/station/app)
