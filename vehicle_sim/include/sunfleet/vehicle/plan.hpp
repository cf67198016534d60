#pragma once
// A mission plan as the vehicle's algorithms see it (the fleet contract), and its verdict.

#include <string>
#include <utility>

#include "sunfleet/fleet/contract.hpp"

namespace sunfleet::vehicle {

using fleet::Plan;
using fleet::Waypoint;

/// The answer to a plan or a command: accepted, or rejected with a reason a person reads.
struct Verdict {
  bool accepted = true;
  std::string reason{};

  static Verdict accept() { return {}; }
  static Verdict reject(std::string reason) { return {false, std::move(reason)}; }
  explicit operator bool() const { return accepted; }
};

}  // namespace sunfleet::vehicle
