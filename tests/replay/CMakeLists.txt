# Replay: the playback clock and the report comparison (pure), then sunfleet-replay as a process
# against real vehicle and station processes on random DDS domains.
sunfleet_test(test_replay SOURCES test_replay.cpp DEPS sunfleet::replay sunfleet::reprocess TIMEOUT 60
  LABELS replay threads)

# Recordings from before AnomalyReport.delta_t_c: decoded, played and reprocessed (real Recorder,
# Player and DDS readers on random domains; the old layout serialized with Fast CDR).
sunfleet_test(test_old_recordings SOURCES test_old_recordings.cpp
  DEPS sunfleet::replay sunfleet::reprocess sunfleet::inspection_node sunfleet::field sunfleet::process fastcdr TIMEOUT 60
  LABELS replay threads)
add_dependencies(test_old_recordings sunfleet-replay)
# sunfleet-replay reprocess marks the recorded mission's unreachable panels (the program itself).
sunfleet_test(test_reprocess_unreachable SOURCES test_reprocess_unreachable.cpp
  DEPS sunfleet::recording sunfleet::report_store sunfleet::field sunfleet::process TIMEOUT 60 LABELS replay)
add_dependencies(test_reprocess_unreachable sunfleet-replay)
