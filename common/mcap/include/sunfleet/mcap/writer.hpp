#pragma once
// Writes MCAP files (https://mcap.dev/spec, major version 0), the container format of rosbag2 and
// Foxglove: schemas, channels and messages, in uncompressed chunks, each followed by its message
// indexes, then a summary section (schemas, channels, statistics, chunk and metadata indexes) with
// its summary offsets, so that readers find anything without scanning the file. CRCs are written.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sunfleet::mcap {

using Metadata = std::map<std::string, std::string>;

struct WriterOptions {
  std::string profile{};  ///< the Header's profile ("" for none; "ros2" for rosbag2 files)
  std::string library = "sunfleet";
  /// A chunk is closed once its records reach this size.
  std::size_t chunk_bytes = std::size_t{4} << 20;
};

/// Not thread-safe. Move-only; the destructor finishes the file as close() does (errors logged).
class Writer {
 public:
  /// Creates (truncates) `file`; throws std::runtime_error naming it when it cannot.
  explicit Writer(const std::filesystem::path& file, WriterOptions options = {});
  ~Writer();
  Writer(Writer&&) noexcept = default;
  Writer& operator=(Writer&&) noexcept = delete;

  /// A schema, e.g. ("sunfleet::msg::Telemetry", "omgidl", IDL text); ids from 1.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel of messages of `schema` on `topic` in `message_encoding` ("cdr"); ids from 0.
  std::uint16_t add_channel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                            const Metadata& metadata = {});
  /// A message; times in nanoseconds since the Unix epoch. Log times should not decrease.
  void write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::span<const std::uint8_t> data);
  /// A named metadata record (key / value text).
  void add_metadata(std::string_view name, const Metadata& metadata);

  /// Writes the last chunk, the summary and the footer. Idempotent. Throws std::runtime_error
  /// naming the file when the disk refuses a write.
  void close();

  std::uint64_t messages() const { return message_count_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length, uncompressed_size;
  };
  struct SchemaRecord {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct ChannelRecord {
    std::uint16_t id, schema;
    std::string topic, encoding;
    Metadata metadata;
  };

  void put(std::span<const std::uint8_t> bytes);
  void put_record(std::uint8_t opcode, const std::vector<std::uint8_t>& body);
  void flush_chunk();

  std::filesystem::path file_;
  WriterOptions options_;
  std::ofstream out_;
  std::uint64_t offset_ = 0;
  std::uint32_t crc_ = 0;  ///< running CRC32 of everything written since the last reset
  bool closed_ = false;

  std::vector<SchemaRecord> schemas_;
  std::vector<ChannelRecord> channels_;
  std::vector<std::pair<std::string, std::uint64_t>> metadata_index_;  ///< name, offset (length below)
  std::vector<std::uint64_t> metadata_lengths_;

  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  ///< time, offset
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::vector<ChunkIndex> chunks_;

  std::uint64_t message_count_ = 0;
  std::uint64_t start_ns_ = 0, end_ns_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
};

/// CRC-32 (IEEE 802.3, as zlib's crc32) of `bytes`, continuing from `crc`.
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

}  // namespace sunfleet::mcap
