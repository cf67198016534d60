#pragma once
// Checks validate() shares with the rest of the library.

#include <cstddef>
#include <string>
#include <vector>

#include "sunfleet/field/field.hpp"

namespace sunfleet::field::checks {

/// What is wrong with the numbers of rows[i], each message starting with "rows[i].".
std::vector<std::string> row_numbers(const Row& row, std::size_t i);

}  // namespace sunfleet::field::checks
