# From camera frames to anomaly reports: geolocation of detections on the panels, merging of
# sightings into reports, coverage per frame, the ingest pipeline into the report store, its DDS
# shell (CameraFrame in, AnomalyReport out) and the scorer against ground truth.
sunfleet_library(inspection
  SOURCES
    src/geolocate.cpp
    src/merge.cpp
    src/coverage.cpp
    src/frame.cpp
    src/frame_queue.cpp
    src/score.cpp
    src/exports.cpp
    src/inspector.cpp
    src/inspection_node.cpp
  DEPS sunfleet::camera sunfleet::field sunfleet::report_store sunfleet::detector sunfleet::dds
    opencv::opencv Eigen3::Eigen
  PRIVATE_DEPS sunfleet::log)
