sunfleet_test(test_plot SOURCES test_plot.cpp DEPS sunfleet::plot Qt6::Gui Qt6::Widgets Qt6::Charts)
sunfleet_test(test_log SOURCES test_log.cpp DEPS sunfleet::log)
