// Arbitrary bytes as a field file: read (bounded parse, every key checked), then validated.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include <sunfleet/bounded_json/parse.hpp>
#include <sunfleet/field/io.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const sunfleet::field::Field f = sunfleet::field::field_from_json(sunfleet::bounded_json::parse(text, "fuzz"), "fuzz");
    (void)sunfleet::field::validate(f);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
