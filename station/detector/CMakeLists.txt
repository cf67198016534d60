# Anomalies in one camera frame. Pure: images in, detections out. Two libraries: the stages
# (candidates and what they look like; a model naming them), and the detector, which is the
# stages with the model trained at build time on frames the project's renderer draws.
sunfleet_library(detector_stages
  SOURCES src/candidates.cpp src/model.cpp
  DEPS sunfleet::field opencv::opencv Eigen3::Eigen)

# The trainer: renders development-family fields (only), trains the random forests with OpenCV's
# ml module and calibrates the confidence, and writes the model as C++. Deterministic: fixed seeds.
find_library(SUNFLEET_OPENCV_ml opencv_ml REQUIRED)
add_executable(train_detector train/train_detector.cpp)
target_link_libraries(train_detector PRIVATE sunfleet_warnings sunfleet::detector_evaluation ${SUNFLEET_OPENCV_ml})
set(SUNFLEET_DETECTOR_MODEL ${CMAKE_CURRENT_BINARY_DIR}/trained_model.cpp)
# Leaks at a build tool's exit are no finding of a sanitizer build.
add_custom_command(OUTPUT ${SUNFLEET_DETECTOR_MODEL}
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0 $<TARGET_FILE:train_detector> ${SUNFLEET_DETECTOR_MODEL}
  DEPENDS train_detector
  COMMENT "Training the detector's classifier on rendered development-family frames"
  VERBATIM)

sunfleet_library(detector
  SOURCES src/detector.cpp ${SUNFLEET_DETECTOR_MODEL}
  DEPS sunfleet::detector_stages)

# The detector scored on rendered frames of a field family: what the trainer calibrates on and
# what the detector's tests and bench_vision report. Header-only.
add_library(sunfleet_detector_evaluation INTERFACE)
add_library(sunfleet::detector_evaluation ALIAS sunfleet_detector_evaluation)
target_include_directories(sunfleet_detector_evaluation INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/evaluation/include)
target_link_libraries(sunfleet_detector_evaluation INTERFACE sunfleet::detector_stages sunfleet::renderer sunfleet::camera
  sunfleet::field)
