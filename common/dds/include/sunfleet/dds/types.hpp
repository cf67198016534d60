#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <sunfleet/msg/sunfleet.h>

/// Typed publish / subscribe over Fast DDS. The only code of sunfleet that touches Fast DDS
/// classes; everything else includes sunfleet/dds/*.hpp and the generated sunfleet/msg types.
namespace sunfleet::dds_io {

/// Opaque 16-byte identity Fast DDS gives an instance (one key value: one vehicle, one report)
/// or an entity (a remote writer, a participant). Equal values name the same thing.
using Handle = std::array<std::uint8_t, 16>;

/// DDS instance state of a key value as the reader sees it.
enum class InstanceState {
  alive,       ///< some writer is alive and has not disposed it
  disposed,    ///< a writer disposed it (e.g. a vehicle shut down cleanly)
  no_writers,  ///< every writer of it is gone or lost its liveliness
};

/// What comes with each sample taken from a reader.
struct SampleInfo {
  /// False for a sample that carries no data, only the news that its instance is no longer
  /// alive (see instance_state); its data fields are then default values.
  bool valid_data = false;
  InstanceState instance_state = InstanceState::alive;
  /// The instance (key value) the sample belongs to; use it to map an invalid sample back to the
  /// vehicle or report id seen in earlier valid samples.
  Handle instance{};
  /// The remote writer that sent it; the same id appears in LivelinessEvent::writer.
  Handle writer{};
  /// Wall-clock time at which the writer wrote it (same host: directly comparable with now()).
  std::chrono::system_clock::time_point source_time{};
};

template <class T>
struct Sample {
  T data;
  SampleInfo info;
};

/// Counts of matched remote endpoints (readers for a writer, writers for a reader).
struct MatchEvent {
  int current = 0;  ///< matched now
  int change = 0;   ///< change since the previous event
  /// The remote endpoint that matched or unmatched; for a reader, the same id a sample's
  /// SampleInfo::writer carries.
  Handle remote{};
};

/// Liveliness of the remote writers of a reader's topic.
struct LivelinessEvent {
  int alive = 0;             ///< writers currently alive
  int not_alive = 0;         ///< writers that stopped asserting liveliness within their lease
  int alive_change = 0;      ///< change of `alive` since the previous event
  int not_alive_change = 0;  ///< change of `not_alive` since the previous event
  Handle writer{};           ///< the writer whose change caused this event
};

/// A reader did not receive a sample of an instance within the topic's deadline period.
struct DeadlineEvent {
  std::uint32_t total = 0;  ///< deadlines missed so far by the reader
  Handle instance{};        ///< the instance that missed the last one
};

enum class LocatorKind { udp_v4, udp_v6, tcp_v4, tcp_v6, shm, other };

/// A transport address a participant announces to its peers.
struct Locator {
  LocatorKind kind = LocatorKind::other;
  std::string address;  ///< dotted / colon IP text for IP kinds, empty for shared memory
  std::uint32_t port = 0;
};

enum class PeerStatus {
  discovered,  ///< a new remote participant
  changed,     ///< a known one changed its QoS
  removed,     ///< it left cleanly
  dropped,     ///< its lease expired (process died, network lost)
};

/// A remote participant of the domain appeared, changed or went away, with the locators it
/// announced: metatraffic (discovery) and default (user data) unicast / multicast.
struct PeerEvent {
  PeerStatus status = PeerStatus::discovered;
  std::string name{};
  Handle id{};
  std::vector<Locator> metatraffic_unicast{};
  std::vector<Locator> metatraffic_multicast{};
  std::vector<Locator> default_unicast{};
  std::vector<Locator> default_multicast{};
};

namespace detail {

/// Fast DDS type support of one generated topic type; defined in the library.
class TypeSupport;

std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::Telemetry>);
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::CameraFrame>);
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::MissionPlan>);
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::MissionAck>);
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::Command>);
std::shared_ptr<const TypeSupport> type_support(std::type_identity<msg::AnomalyReport>);

}  // namespace detail

/// A topic type of idl/sunfleet.idl.
template <class T>
concept Message = requires {
  detail::type_support(std::type_identity<T>{});
};

}  // namespace sunfleet::dds_io
