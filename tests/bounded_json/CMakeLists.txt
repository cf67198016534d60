sunfleet_test(test_bounded_json SOURCES test_bounded_json.cpp test_keys.cpp
  DEPS sunfleet::bounded_json
  LABELS bounded_json)
