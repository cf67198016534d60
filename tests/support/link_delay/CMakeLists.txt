# link_delay: the delay and the blackouts of the lossy-link mission tests, from a netfilter queue
# (this kernel has no netem). Debian's libnetfilter-queue-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETFILTER_QUEUE IMPORTED_TARGET libnetfilter_queue)
if(NETFILTER_QUEUE_FOUND)
  sunfleet_program(link_delay SOURCES link_delay.cpp
    DEPS PkgConfig::NETFILTER_QUEUE sunfleet::process CLI11::CLI11)
  sunfleet_test(test_link_delay SOURCES test_delay_line.cpp TIMEOUT 30 LABELS support)
else()
  message(STATUS "libnetfilter_queue not found (scripts/deps installs it): no link_delay, no lossy-link tests")
endif()
