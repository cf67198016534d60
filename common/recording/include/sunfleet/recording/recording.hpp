#pragma once
// The recording format: one SQLite file holding DDS samples exactly as they travelled (the
// serialized CDR payload), with their topic, type, instance key, writer and time stamps, plus
// metadata about the mission. Laid out like rosbag2's sqlite3 storage (topics, messages,
// metadata) so that `sqlite3 FILE` can read it:
//
//   sqlite3 mission.sfrec "SELECT t.name, count(*) FROM messages m JOIN topics t
//                          ON t.id = m.topic_id GROUP BY t.name"
//
// No DDS inside: the payload is opaque bytes here; sunfleet/dds/cdr.hpp decodes it.

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sunfleet::recording {

/// Wall-clock time in nanoseconds since the Unix epoch (UTC), as every time of a recording.
using Nanoseconds = std::int64_t;

Nanoseconds now_ns();

/// The schema this build writes; files of an older schema are migrated when opened for writing,
/// read as they are otherwise; files of a newer one are refused with a message saying so.
inline constexpr int kSchemaVersion = 2;

/// Opaque 16-byte DDS identity (instance key hash, writer GUID), as sunfleet::dds_io::Handle.
using Handle = std::array<std::uint8_t, 16>;

/// What a sample says about its instance: data, or the news that it stopped being alive.
enum class SampleKind : std::uint8_t {
  data = 0,
  disposed = 1,    ///< a writer disposed the instance (no payload)
  no_writers = 2,  ///< its last writer went away or lost its liveliness (no payload)
};

/// A topic of the recording.
struct Topic {
  int id = 0;            ///< as in the topics table, from 1
  std::string name{};      ///< "sunfleet/telemetry"
  std::string type{};      ///< DDS type name, "sunfleet::msg::Telemetry"
  std::string encoding{};  ///< payload encoding: "cdr" (with its 4-byte encapsulation header)
  std::string key_name{};  ///< the key field: "vehicle_id", "report_id"
};

/// One recorded sample.
struct Sample {
  std::int64_t id = 0;  ///< position in recorded order, from 1 (the messages table's id)
  int topic = 0;        ///< Topic::id
  /// The instance's key value (vehicle id, report id); empty when the payload could not be
  /// decoded at recording time.
  std::string key{};
  Handle instance{};           ///< DDS instance handle (key hash) as the recorder saw it
  Handle writer{};             ///< GUID of the DDS writer that sent it
  std::int64_t sequence = 0;   ///< the writer's sequence number of the sample
  Nanoseconds source_ns = 0;   ///< the writer's source time stamp
  Nanoseconds receive_ns = 0;  ///< when the recorder received it; never decreases along the file
  SampleKind kind = SampleKind::data;
  /// Serialized CDR payload exactly as received, encapsulation header included; empty for
  /// kinds other than data, and when a Filter asked for no payloads.
  std::vector<std::uint8_t> payload{};
};

/// What a recording says about itself (the metadata table, one key a row).
struct Metadata {
  std::string mission_id{};
  std::string field_name{};           ///< the field file's name (path as given at recording)
  std::string field_json{};           ///< the field file's text, embedded
  std::vector<std::string> fleet{};   ///< vehicle ids known when recording started
  std::string software_version{};     ///< sunfleet version that recorded it
  std::string idl{};                  ///< the IDL text of every topic type (idl/sunfleet.idl)
  int domain = -1;                  ///< DDS domain recorded
  Nanoseconds start_ns = 0;         ///< recording started
  std::optional<Nanoseconds> end_ns{};  ///< recording ended cleanly; absent after a crash
  /// Any other key / value the recorder's caller set.
  std::map<std::string, std::string> extra{};
};

}  // namespace sunfleet::recording
