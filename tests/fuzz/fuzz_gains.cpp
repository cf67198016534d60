// Arbitrary bytes as a controller gains file.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include <sunfleet/bounded_json/parse.hpp>
#include <sunfleet/flight/gains.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)sunfleet::flight::controller_config_from_json(sunfleet::bounded_json::parse(text, "fuzz"), "fuzz");
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
