sunfleet_test(test_field
  SOURCES test_geometry.cpp test_index.cpp test_generate.cpp test_files.cpp
  DEPS sunfleet::field nlohmann_json::nlohmann_json GTest::gmock)
