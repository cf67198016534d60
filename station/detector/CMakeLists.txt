# Anomalies in one camera frame, found with classic vision. Pure: images in, detections out.
sunfleet_library(detector
  SOURCES src/detector.cpp
  DEPS sunfleet::field opencv::opencv Eigen3::Eigen)
