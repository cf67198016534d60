// Arbitrary bytes as a ground-truth file over a small generated field.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include <sunfleet/bounded_json/parse.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/truth.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sunfleet::field::Field field = sunfleet::field::generate(2, 4, 0, 1).field;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto truth = sunfleet::field::truth_from_json(sunfleet::bounded_json::parse(text, "fuzz"), "fuzz", field);
    (void)sunfleet::field::validate(truth, field);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
