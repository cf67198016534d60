# The shared command-line conventions: exit codes, parse errors, validator messages.
sunfleet_test(test_cli SOURCES test_cli.cpp DEPS sunfleet::cli LABELS cli)

# Every program run as a process for its command line: help, exit codes, bounds in words.
sunfleet_test(test_program_cli SOURCES test_program_cli.cpp DEPS sunfleet::cli sunfleet::process LABELS cli)
add_dependencies(test_program_cli sunfleet-tune sunfleet-station sunfleet-vehicle sunfleet-replay)
if(SUNFLEET_GUI)
  add_dependencies(test_program_cli sunfleet-gui)
  target_compile_definitions(test_program_cli PRIVATE SUNFLEET_WITH_GUI=1)
endif()
