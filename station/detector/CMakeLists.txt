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
target_link_libraries(train_detector PRIVATE sunfleet_warnings sunfleet::detector_stages sunfleet::renderer sunfleet::camera
  sunfleet::field ${SUNFLEET_OPENCV_ml})
target_include_directories(train_detector PRIVATE ${PROJECT_SOURCE_DIR}/tests/detector ${PROJECT_SOURCE_DIR}/tests/renderer)
target_compile_definitions(train_detector PRIVATE SUNFLEET_ARTIFACT_DIR="${SUNFLEET_ARTIFACT_DIR}")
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
