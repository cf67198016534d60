// Arbitrary bytes into the bounded JSON parser: refused or parsed, never a crash or a deep recursion.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include <sunfleet/bounded_json/parse.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)sunfleet::bounded_json::parse(text, "fuzz", {.max_bytes = 1 << 20, .max_depth = 64});
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
