#pragma once
// Samples as serialized CDR (with the 4-byte encapsulation header, exactly as DDS sends them)
// and back, without a DDS participant: for recordings and their readers.

#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <sunfleet/dds/types.hpp>

namespace sunfleet::dds_io {

namespace detail {
std::vector<std::uint8_t> to_cdr(const TypeSupport& type, const void* sample);
/// Throws std::invalid_argument saying why the payload does not deserialize.
void from_cdr(const TypeSupport& type, std::span<const std::uint8_t> payload, void* sample);
std::string type_name(const TypeSupport& type);
}  // namespace detail

/// DDS type name of T, e.g. "sunfleet::msg::Telemetry".
template <Message T>
std::string type_name() {
  return detail::type_name(*detail::type_support(std::type_identity<T>{}));
}

template <Message T>
std::vector<std::uint8_t> to_cdr(const T& sample) {
  return detail::to_cdr(*detail::type_support(std::type_identity<T>{}), &sample);
}

/// Throws std::invalid_argument saying why when `payload` is not a serialized T (truncated,
/// unknown encapsulation, a length beyond the payload).
template <Message T>
T from_cdr(std::span<const std::uint8_t> payload) {
  T sample;
  detail::from_cdr(*detail::type_support(std::type_identity<T>{}), payload, &sample);
  return sample;
}

}  // namespace sunfleet::dds_io
