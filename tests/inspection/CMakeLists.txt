# From frames to reports: geolocation, merging, coverage, decoding, the scorer, on real OpenCV
# images and real SQLite stores; the pipeline with the real detector on rendered frames.
sunfleet_test(test_inspection
  SOURCES test_geolocate.cpp test_merge.cpp test_score.cpp test_frame.cpp test_coverage.cpp test_inspector.cpp
  DEPS sunfleet::inspection sunfleet::renderer
  TIMEOUT 60 LABELS inspection)
