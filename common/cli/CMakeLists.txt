# The command-line conventions every sunfleet program shares: one exit-code table, argument
# parsing that turns every CLI11 error into "bad arguments", and validators with plain messages.
sunfleet_library(cli SOURCES src/cli.cpp DEPS CLI11::CLI11 PRIVATE_DEPS sunfleet::fleet sunfleet::bounded_json)
