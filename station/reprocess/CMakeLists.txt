# Re-inspection of a recording's camera frames with today's inspection, and the comparison of its
# reports with the ones recorded live.
sunfleet_library(reprocess
  SOURCES src/reprocess.cpp src/diff.cpp
  DEPS sunfleet::recording sunfleet::inspection_node sunfleet::report_store sunfleet::field Eigen3::Eigen
  PRIVATE_DEPS sunfleet::replay sunfleet::dds sunfleet::log fmt::fmt nlohmann_json::nlohmann_json)
