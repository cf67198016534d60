sunfleet_library(field
  SOURCES
    src/polygon.cpp
    src/field.cpp
    src/validate.cpp
    src/grid.cpp
    src/index.cpp
    src/reader.cpp
    src/io.cpp
    src/truth.cpp
    src/generate.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS sunfleet::bounded_json)

# The field `./scripts/run demo` flies and its ground truth: generate(4, 12, 10, 1) written by
# write_generated(); tests/field checks the files still equal that output.
sunfleet_share(field_data FILES
  data/default_field.json
  data/default_truth.json)
add_dependencies(sunfleet_field field_data)
