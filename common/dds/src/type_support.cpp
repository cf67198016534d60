#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/NotEnoughMemoryException.h>

#include <sunfleet/fleet/contract.hpp>
#include <sunfleet/msg/sunfleetPubSubTypes.h>

#include "core.hpp"

namespace sunfleet::dds_io::detail {

namespace {

/// Serialises the key into a buffer of the size fastddsgen allots to it, as Fast DDS's getKey()
/// does, but catches the overflow that would escape from getKey() inside DataWriter::write().
template <class T>
bool key_fits(const void* sample) {
  std::vector<char> buffer(T::getKeyMaxCdrSerializedSize());
  eprosima::fastcdr::FastBuffer fast_buffer(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast_buffer, eprosima::fastcdr::Cdr::BIG_ENDIANNESS);
  try {
    static_cast<const T*>(sample)->serializeKey(cdr);
  } catch (const eprosima::fastcdr::exception::NotEnoughMemoryException&) {
    return false;
  }
  return true;
}

/// Every topic type is keyed by its vehicle, except the reports, keyed by their own id.
template <class T>
std::string key_of(const void* sample) {
  return std::string(static_cast<const T*>(sample)->vehicle_id());
}

/// The IDL's bound of the vehicle id (fastddsgen makes string<N> a fixed_string<N>) is the one
/// the programs check ids against.
template <class T>
constexpr bool bound_is_the_contracts =
    std::remove_cvref_t<decltype(std::declval<const T&>().vehicle_id())>::max_size == fleet::kMaxVehicleIdLength;
static_assert(bound_is_the_contracts<msg::Telemetry> && bound_is_the_contracts<msg::CameraFrame> &&
                  bound_is_the_contracts<msg::MissionPlan> && bound_is_the_contracts<msg::MissionAck> &&
                  bound_is_the_contracts<msg::Command>,
              "the vehicle_id bound of idl/sunfleet.idl differs from fleet::kMaxVehicleIdLength");
template <>
std::string key_of<msg::AnomalyReport>(const void* sample) {
  return static_cast<const msg::AnomalyReport*>(sample)->report_id();
}

template <class T, class PubSubType>
std::shared_ptr<const TypeSupport> make() {
  return std::make_shared<const TypeSupport>(fdds::TypeSupport(new PubSubType()), &key_fits<T>,
                                             &key_of<T>, !std::is_same_v<T, msg::AnomalyReport>);
}

}  // namespace

std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::Telemetry>) {
  return make<msg::Telemetry, msg::TelemetryPubSubType>();
}
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::CameraFrame>) {
  return make<msg::CameraFrame, msg::CameraFramePubSubType>();
}
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::MissionPlan>) {
  return make<msg::MissionPlan, msg::MissionPlanPubSubType>();
}
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::MissionAck>) {
  return make<msg::MissionAck, msg::MissionAckPubSubType>();
}
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::Command>) {
  return make<msg::Command, msg::CommandPubSubType>();
}
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::AnomalyReport>) {
  return make<msg::AnomalyReport, msg::AnomalyReportPubSubType>();
}

}  // namespace sunfleet::dds_io::detail
