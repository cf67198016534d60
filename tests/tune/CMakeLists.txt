sunfleet_test(test_pso SOURCES test_pso.cpp DEPS sunfleet::tune)
sunfleet_test(test_tuning SOURCES test_tuning.cpp test_study.cpp DEPS sunfleet::tune TIMEOUT 600)
