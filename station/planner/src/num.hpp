#pragma once
// Numbers in the planner's messages, as short as the value allows ("12.5", "1e+06").

#include <sstream>
#include <string>

namespace sunfleet::planner::detail {

inline std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace sunfleet::planner::detail
