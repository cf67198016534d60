#pragma once
// Records a DDS domain into a recording file: every sunfleet topic, each sample's serialized
// payload exactly as it arrived, with its instance, writer and time stamps.
//
//   replay::Recorder recorder({.domain = 17, .file = "out/m1/mission.sfrec",
//                              .metadata = {.mission_id = "m1", .fleet = {"uav1", "uav2"}},
//                              .field_file = "field.json"});
//   ...                                     // the mission flies
//   const replay::RecorderStats stats = recorder.stop();

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/recording/recording.hpp>

namespace sunfleet::replay {

struct RecorderConfig {
  int domain = 0;
  /// Participant profile of the QoS file; empty: the localhost default.
  std::string profile{};
  /// Empty: dds_io::default_qos_file().
  std::filesystem::path qos_file{};
  /// The recording to create; it must not exist.
  std::filesystem::path file{};
  /// Topic names to record; empty: every sunfleet topic.
  std::vector<std::string> topics{};
  /// Mission id, fleet, ...: software_version, idl, domain and start_ns are filled in.
  recording::Metadata metadata{};
  /// When set, its text is embedded as metadata.field_json (and its path as field_name).
  std::filesystem::path field_file{};
  /// DDS-Security (a station or recorder identity of the fleet PKI: it reads every partition);
  /// empty: a plain participant.
  std::optional<dds_io::Security> security{};
};

struct TopicStats {
  std::string topic{};
  std::int64_t samples = 0;  ///< received, with data or instance-state news
  std::int64_t bytes = 0;    ///< payload bytes received
  /// Samples lost on the way: gaps in the sequence numbers of each writer after its first sample
  /// seen, which counts every sample that never reached the recorder, whatever dropped it.
  std::int64_t lost = 0;
  /// DDS's own sample-lost count for the reader (the losses the transport noticed; a subset of
  /// `lost` where both see them).
  std::int64_t dds_lost = 0;
  std::int64_t undecodable = 0;  ///< recorded, but their payload did not deserialize (logged)
};

struct RecorderStats {
  std::vector<TopicStats> topics{};  ///< in the order of RecorderConfig::topics
  std::int64_t samples = 0;        ///< sum over topics
  std::int64_t lost = 0;           ///< sum over topics
  std::int64_t written = 0;        ///< committed to the file
  std::int64_t dropped = 0;        ///< received but refused by a full write queue (0 normally)
  double seconds = 0.0;            ///< recording time so far
  std::filesystem::path file{};
};

/// Subscribes to the topics on construction and records until stop() or destruction. Thread-safe.
class Recorder {
 public:
  /// Throws std::invalid_argument for an unknown topic name, an existing output file or a bad
  /// field file / QoS file / domain, std::runtime_error when DDS or SQLite cannot start.
  explicit Recorder(RecorderConfig config);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  RecorderStats stats() const;

  /// Stores a metadata key in the file (e.g. the mission id once it is known).
  void set_metadata(std::string_view key, std::string_view value);

  /// Stops receiving, writes what is queued, marks the file closed cleanly and closes it;
  /// returns the final statistics. Idempotent.
  RecorderStats stop();

  const std::filesystem::path& file() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunfleet::replay
