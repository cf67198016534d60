sunfleet_test(test_route SOURCES test_route.cpp
  DEPS sunfleet::route sunfleet::field
  LABELS route)
