#include <sunfleet/dds/cdr.hpp>

#include <algorithm>
#include <exception>
#include <stdexcept>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "core.hpp"

namespace sunfleet::dds_io::detail {

namespace rtps = eprosima::fastrtps::rtps;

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
