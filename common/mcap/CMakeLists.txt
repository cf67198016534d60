# MCAP (mcap.dev) writer: chunked, indexed, with the summary section; no compression.
sunfleet_library(mcap
  SOURCES src/writer.cpp
  PRIVATE_DEPS sunfleet::log)
