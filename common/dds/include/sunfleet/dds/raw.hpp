#pragma once
// Type-erased DDS endpoints that carry serialized samples (CDR bytes as they travel) instead of
// message objects: what a recorder subscribes with and a player republishes with, so that a
// sample goes through unchanged, instance key and all. Created by Participant::raw_reader() /
// raw_writer(); QoS comes from the same XML profiles as the typed endpoints (topic_of).

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <sunfleet/dds/types.hpp>
#include <sunfleet/dds/writer.hpp>

namespace sunfleet::dds_io {

/// A sunfleet topic with its DDS type and profiles, without the C++ type.
struct TopicDescription {
  std::string_view name{};  ///< "sunfleet/telemetry"
  std::string type{};       ///< "sunfleet::msg::Telemetry"
  std::string_view writer_profile{};
  std::string_view reader_profile{};
  bool vehicle_keyed = true;  ///< keyed by vehicle_id (false: AnomalyReport, keyed by report_id)
};

/// Every topic of idl/sunfleet.idl, in a fixed order.
const std::vector<TopicDescription>& sunfleet_topics();
/// The sunfleet topic of that name or DDS type name; nullptr when there is none.
const TopicDescription* find_topic(std::string_view name_or_type);

/// The key value (vehicle id, report id) of a serialized sample of `topic`. Throws
/// std::invalid_argument saying why when the payload does not deserialize.
std::string key_of(const TopicDescription& topic, std::span<const std::uint8_t> payload);

struct RawSample {
  /// Serialized payload with its encapsulation header; empty for info.valid_data false.
  std::vector<std::uint8_t> payload{};
  SampleInfo info{};
  /// The writer's sequence number of the sample (consecutive per writer: a gap is a loss).
  std::int64_t sequence = 0;
  /// When this participant received it.
  std::chrono::system_clock::time_point reception_time{};
};

/// The reader's DDS sample-lost status changed.
struct SampleLostEvent {
  std::int32_t total = 0;
  std::int32_t change = 0;
};

/// Callbacks of a raw reader; the rules of ReaderCallbacks apply (Fast DDS threads, short,
/// thread-safe, one on_sample at a time).
struct RawReaderCallbacks {
  /// A sample with data, or the news that an instance stopped being alive (valid_data false).
  std::function<void(RawSample&&)> on_sample{};
  std::function<void(const SampleLostEvent&)> on_sample_lost{};
  std::function<void(const MatchEvent&)> on_matched{};
};

namespace detail {
class ParticipantCore;
}

class RawReader {
 public:
  RawReader(std::shared_ptr<detail::ParticipantCore> participant, const TopicDescription& topic,
            RawReaderCallbacks callbacks);
  ~RawReader();
  RawReader(RawReader&&) noexcept;
  RawReader& operator=(RawReader&&) noexcept;

  int matched_writers() const;
  bool wait_for_writers(int count, std::chrono::milliseconds timeout) const;
  const std::string& topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class RawWriter {
 public:
  RawWriter(std::shared_ptr<detail::ParticipantCore> participant, const TopicDescription& topic,
            WriterCallbacks callbacks);
  ~RawWriter();
  RawWriter(RawWriter&&) noexcept;
  RawWriter& operator=(RawWriter&&) noexcept;

  /// Sends a serialized sample of the topic's type as the instance `instance` (the key hash its
  /// original writer gave it). Throws std::runtime_error when Fast DDS refuses it.
  void write(std::span<const std::uint8_t> payload, const Handle& instance);
  /// Disposes the instance `instance` for every reader.
  void dispose(const Handle& instance);
  /// Tells readers the writer is alive without sending a sample (e.g. while a replay is paused:
  /// telemetry's liveliness is asserted by its samples).
  void assert_liveliness();

  int matched_readers() const;
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const;
  const std::string& topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunfleet::dds_io
