#include <sunfleet/dds/cdr.hpp>

#include <algorithm>
#include <exception>
#include <stdexcept>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <sunfleet/fleet/contract.hpp>

#include "core.hpp"

namespace sunfleet::dds_io::detail {

namespace rtps = eprosima::fastrtps::rtps;

namespace {

/// The generated types keep the first fleet::kMaxVehicleIdLength characters of a longer vehicle
/// id and drop the rest without a word; such an id (a recording from before the bound, a peer
/// with other types) is refused here instead. Every per-vehicle type has its key first, so its
/// CDR string length (NUL included) follows the 4-byte encapsulation header.
void check_vehicle_id(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 8) return;  // the deserializer names the truncated payload
  const bool little = bytes[1] == 1;
  std::uint32_t length = 0;
  for (int i = 0; i < 4; ++i) length |= std::uint32_t{bytes[4 + (little ? i : 3 - i)]} << (8 * i);
  if (length > fleet::kMaxVehicleIdLength + 1) {
    throw std::invalid_argument("its vehicle_id has " + std::to_string(length - 1) + " characters, at most " +
                                std::to_string(fleet::kMaxVehicleIdLength) + " fit the key");
  }
}

}  // namespace

std::string type_name(const TypeSupport& type) { return type.name(); }

std::vector<std::uint8_t> to_cdr(const TypeSupport& type, const void* sample) {
  fdds::TypeSupport t = type.fastdds();
  // Fast DDS takes the sample as void* but only reads it.
  void* data = const_cast<void*>(sample);
  rtps::SerializedPayload_t payload(t.get_serialized_size_provider(data)());
  if (!t.serialize(data, &payload)) {
    throw std::invalid_argument(type.name() + ": the sample does not fit its serialized size");
  }
  return {payload.data, payload.data + payload.length};
}

void from_cdr(const TypeSupport& type, std::span<const std::uint8_t> bytes, void* sample) {
  if (bytes.size() < 4) {
    throw std::invalid_argument("a payload of " + std::to_string(bytes.size()) +
                                " bytes is shorter than the 4-byte CDR encapsulation header");
  }
  // Plain CDR, big or little endian: what the generated types write and read.
  if (bytes[0] != 0 || bytes[1] > 1) {
    throw std::invalid_argument("unknown CDR encapsulation 0x" + std::to_string(bytes[0]) + "/" +
                                std::to_string(bytes[1]) + " (not plain CDR)");
  }
  if (type.per_vehicle()) check_vehicle_id(bytes);
  rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  bool ok = false;
  try {
    ok = type.fastdds().deserialize(&payload, sample);
  } catch (const std::exception& e) {
    throw std::invalid_argument("the " + std::to_string(bytes.size()) + "-byte payload is not a " +
                                type.name() + ": " + e.what());
  }
  if (!ok) {
    throw std::invalid_argument("the " + std::to_string(bytes.size()) + "-byte payload is not a " +
                                type.name() + ": it ends before the sample does (truncated?)");
  }
}

}  // namespace sunfleet::dds_io::detail
