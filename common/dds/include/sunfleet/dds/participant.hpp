#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <sunfleet/dds/raw.hpp>
#include <sunfleet/dds/reader.hpp>
#include <sunfleet/dds/topics.hpp>
#include <sunfleet/dds/types.hpp>
#include <sunfleet/dds/writer.hpp>

namespace sunfleet::dds_io {

/// The participant profile every process uses unless told otherwise: localhost only.
inline constexpr std::string_view default_profile = "sunfleet_localhost";

/// What the default profile becomes for a participant with DDS-Security: localhost only, with
/// the builtin authentication, access control and cryptography plugins.
inline constexpr std::string_view secure_profile = "sunfleet_secure";

/// Largest DDS domain id whose well-known UDP ports still fit in 16 bits for every participant id
/// the default profile's initial peers reach (0..119, sunfleet_qos.xml): 232 would leave room
/// for 62 participants per host only.
inline constexpr int max_domain = 231;

/// The QoS profiles file: $SUNFLEET_QOS_FILE when set and not empty, else
/// <directory of the running executable>/../share/sunfleet/sunfleet_qos.xml, where the build and
/// the install put it. Whether the file exists is checked when a participant is created.
std::filesystem::path default_qos_file();

/// The domain id in $SUNFLEET_DOMAIN, or `fallback` when it is unset or empty. Throws
/// std::invalid_argument naming the variable for a value that is not an integer in
/// [0, max_domain], and for a fallback out of that range.
int domain_from_env_or(int fallback);

/// DDS-Security of a participant: an identity of a fleet PKI made by scripts/fleet-pki. The
/// participant authenticates with DIR/identities/<identity>/ (certificate, key, permissions
/// signed by DIR/ca/ca.pem, revocations in DIR/ca/crl.pem) under DIR/governance.p7s.
///
/// Permissions are per topic and partition, so in secure mode the per-vehicle topics (Telemetry,
/// CameraFrame, MissionPlan, MissionAck, Command) travel in a partition named after the vehicle:
/// a drone (role file "drone") publishes and subscribes only in its own partition; a station
/// reads every partition, keeps only the samples whose vehicle id is the partition their writer
/// was authorised for (a drone cannot speak for another), and writes each vehicle's plans and
/// commands through a writer of that vehicle's partition, so no drone receives another's. The
/// plain (non-secure) topology has no partitions.
struct Security {
  std::filesystem::path dir;
  std::string identity;
};

/// `--secure DIR` of the programs: no security for an empty DIR.
inline std::optional<Security> security_from(const std::filesystem::path& dir,
                                             std::string identity) {
  if (dir.empty()) return std::nullopt;
  return Security{.dir = dir, .identity = std::move(identity)};
}

struct ParticipantConfig {
  int domain = 0;
  /// A participant profile of the QoS file; with `security` the default profile stands for
  /// secure_profile, and any other profile must select the DDS-Security plugins itself.
  std::string profile = std::string(default_profile);
  /// Empty: default_qos_file().
  std::filesystem::path qos_file{};
  /// Shown to the other participants (PeerEvent::name); empty keeps the profile's.
  std::string name{};
  /// Remote participants appearing and leaving; called on a Fast DDS thread (see
  /// WriterCallbacks for the rules).
  std::function<void(const PeerEvent&)> on_peer{};
  /// Empty: no DDS-Security (the default demo).
  std::optional<Security> security{};
};

/// One DDS domain participant, created from a profile of the XML QoS file. Writers and readers
/// made from it share its topics and keep it alive: the DDS participant is deleted when the last
/// of the Participant, its writers and readers is destroyed. Move-only.
class Participant {
 public:
  /// Throws std::invalid_argument for a missing or unreadable QoS file, an unknown profile, a
  /// domain id outside [0, max_domain] or an identity missing from the PKI directory,
  /// std::runtime_error when Fast DDS cannot create it (with security: a certificate expired,
  /// revoked or not signed by the fleet CA, permissions that do not match it).
  explicit Participant(ParticipantConfig config = {});
  ~Participant();
  Participant(Participant&&) noexcept;
  Participant& operator=(Participant&&) noexcept;

  /// A writer of T on `topic` with the data_writer profile `profile`, e.g.
  /// `participant.writer<msg::Telemetry>("sunfleet/telemetry", "telemetry_writer")`.
  /// Throws std::invalid_argument for an unknown profile or a topic already used with another
  /// type.
  template <Message T>
  Writer<T> writer(std::string_view topic, std::string_view profile,
                   WriterCallbacks callbacks = {}) const {
    return Writer<T>(detail::UntypedWriter(core_, detail::type_support(std::type_identity<T>{}),
                                           topic, profile, std::move(callbacks)));
  }

  /// A reader of T on `topic` with the data_reader profile `profile`; same errors as writer().
  template <Message T>
  Reader<T> reader(std::string_view topic, std::string_view profile,
                   ReaderCallbacks<T> callbacks = {}) const {
    return Reader<T>(detail::UntypedReader(core_, detail::type_support(std::type_identity<T>{}),
                                           topic, profile, Reader<T>::erase(std::move(callbacks))));
  }

  /// A writer of T on its sunfleet topic with its profile (topic_of), e.g.
  /// `participant.writer<msg::Telemetry>()`.
  template <Message T>
  Writer<T> writer(WriterCallbacks callbacks = {}) const {
    constexpr TopicSpec spec = topic_of(std::type_identity<T>{});
    return writer<T>(spec.name, spec.writer_profile, std::move(callbacks));
  }

  /// A reader of T on its sunfleet topic with its profile (topic_of).
  template <Message T>
  Reader<T> reader(ReaderCallbacks<T> callbacks = {}) const {
    constexpr TopicSpec spec = topic_of(std::type_identity<T>{});
    return reader<T>(spec.name, spec.reader_profile, std::move(callbacks));
  }

  /// A reader of serialized samples on a sunfleet topic, with its reader profile (raw.hpp).
  RawReader raw_reader(const TopicDescription& topic, RawReaderCallbacks callbacks = {}) const {
    return RawReader(core_, topic, std::move(callbacks));
  }

  /// A writer of serialized samples on a sunfleet topic, with its writer profile (raw.hpp).
  RawWriter raw_writer(const TopicDescription& topic, WriterCallbacks callbacks = {}) const {
    return RawWriter(core_, topic, std::move(callbacks));
  }

  int domain() const;
  const std::string& profile() const;

 private:
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace sunfleet::dds_io
