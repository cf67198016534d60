# Parsing JSON from outside (files people edit, records in the station database) within limits on
# size and nesting, so that a hostile or broken document is refused with its reason instead of
# exhausting the stack or the memory.
sunfleet_library(bounded_json
  SOURCES src/parse.cpp src/keys.cpp
  DEPS nlohmann_json::nlohmann_json)
