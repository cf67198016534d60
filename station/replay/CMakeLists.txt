# Record and replay over DDS: the Recorder (raw-CDR readers into a recording file) and the Player
# (a recording republished with its timing), plus decoding recorded samples into message types.
sunfleet_library(replay
  SOURCES
    src/recorder.cpp
    src/playback_clock.cpp
    src/player.cpp
    src/decode.cpp
  DEPS sunfleet::recording sunfleet::dds
  PRIVATE_DEPS sunfleet::log fmt::fmt)
target_compile_definitions(sunfleet_replay PRIVATE SUNFLEET_VERSION="${PROJECT_VERSION}")
