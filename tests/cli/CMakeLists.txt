# The shared command-line conventions: exit codes, parse errors, validator messages.
sunfleet_test(test_cli SOURCES test_cli.cpp DEPS sunfleet::cli LABELS cli)
