#pragma once
// Checks validate() shares with the rest of the library.

#include <cstddef>
#include <string>
#include <vector>

#include "sunfleet/field/field.hpp"

namespace sunfleet::field::checks {

/// What is wrong with the numbers of rows[i], each message starting with "rows[i].".
std::vector<std::string> row_numbers(const Row& row, std::size_t i);

/// Findings of one kind listed before a pairwise check stops looking: a file with every item on
/// top of every other would otherwise cost time and messages in proportion to the pairs.
inline constexpr std::size_t kMaxListed = 50;

/// The line that ends a list cut at kMaxListed ("more rows overlap; only the first 50 ...").
inline std::string more_not_listed(const std::string& items) {
  return "more " + items + " overlap; only the first " + std::to_string(kMaxListed) + " overlaps are listed";
}

}  // namespace sunfleet::field::checks
