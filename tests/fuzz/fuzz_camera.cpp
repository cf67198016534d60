// Arbitrary bytes as a camera file (camera.json: the spec the planner and the station read, and
// the simulation keys the vehicle reads), through the vehicle's reader, which reads both.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include <sunfleet/bounded_json/parse.hpp>
#include <sunfleet/vehicle/camera_config.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)sunfleet::vehicle::camera_config_from_json(sunfleet::bounded_json::parse(text, "fuzz"), "fuzz");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
