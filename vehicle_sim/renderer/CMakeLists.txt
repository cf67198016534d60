# The synthetic camera: visible and thermal frames of the field drawn with OpenCV from a pose,
# with the imperfections of a real sensor. Pure: no DDS, no files.
sunfleet_library(renderer
  SOURCES
    src/renderer.cpp
    src/ground.cpp
    src/anomalies.cpp
    src/imperfections.cpp
  DEPS sunfleet::camera sunfleet::field opencv::opencv Eigen3::Eigen)
