// Arbitrary bytes as a waypoint file for `sunfleet-station fly`.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include <sunfleet/station/plan.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)sunfleet::station::parse_plan(text, "fuzz");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
