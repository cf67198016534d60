# Replay: the playback clock and the report comparison (pure), then sunfleet-replay as a process
# against real vehicle and station processes on random DDS domains.
sunfleet_test(test_replay SOURCES test_replay.cpp DEPS sunfleet::replay sunfleet::reprocess TIMEOUT 60
  LABELS replay threads)

