# Parsing JSON from outside (files people edit, records in the station database) within limits on
# size and nesting, so that a hostile or broken document is refused with its reason instead of
# exhausting the stack or the memory; and the words every message about a wrong value uses
# (message.hpp), for the readers that list every mistake of a file as for those that stop at one.
sunfleet_library(bounded_json
  SOURCES src/parse.cpp src/keys.cpp src/message.cpp
  DEPS nlohmann_json::nlohmann_json)
