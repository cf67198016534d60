# From camera frames to anomaly reports: geolocation of detections on the panels, merging of
# sightings into reports, coverage per frame, the ingest pipeline into the report store and the
# scorer against ground truth. No DDS.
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
  DEPS sunfleet::camera sunfleet::field sunfleet::report_store sunfleet::detector
    opencv::opencv Eigen3::Eigen
  PRIVATE_DEPS sunfleet::log)
# Its DDS shell, InspectionNode: CameraFrame in, AnomalyReport out.
sunfleet_library(inspection_node
  SOURCES src/inspection_node.cpp
  DEPS sunfleet::inspection sunfleet::dds
  PRIVATE_DEPS sunfleet::log)
