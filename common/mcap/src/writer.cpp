#include <sunfleet/mcap/writer.hpp>

#include <array>
#include <limits>
#include <stdexcept>

#include <sunfleet/log/log.hpp>

namespace sunfleet::mcap {

namespace {

constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

namespace op {
constexpr std::uint8_t header = 0x01, footer = 0x02, schema = 0x03, channel = 0x04, message = 0x05, chunk = 0x06,
                       message_index = 0x07, chunk_index = 0x08, statistics = 0x0B, metadata = 0x0C,
                       metadata_index = 0x0D, summary_offset = 0x0E, data_end = 0x0F;
}

/// Little-endian serialization of the spec's field types.
class Bytes {
 public:
  Bytes& u8(std::uint8_t v) {
    b_.push_back(v);
    return *this;
  }
  Bytes& u16(std::uint16_t v) { return le(v, 2); }
  Bytes& u32(std::uint32_t v) { return le(v, 4); }
  Bytes& u64(std::uint64_t v) { return le(v, 8); }
  Bytes& str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b_.insert(b_.end(), s.begin(), s.end());
    return *this;
  }
  /// uint32-length-prefixed bytes.
  Bytes& blob32(std::span<const std::uint8_t> data) {
    u32(static_cast<std::uint32_t>(data.size()));
    return raw(data);
  }
  Bytes& raw(std::span<const std::uint8_t> data) {
    b_.insert(b_.end(), data.begin(), data.end());
    return *this;
  }
  Bytes& map(const Metadata& m) {
    Bytes body;
    for (const auto& [k, v] : m) body.str(k).str(v);
    return blob32(body.get());
  }
  const std::vector<std::uint8_t>& get() const { return b_; }

 private:
  Bytes& le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
  std::vector<std::uint8_t> b_;
};

std::span<const std::uint8_t> bytes_of(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

std::vector<std::uint8_t> record(std::uint8_t opcode, const std::vector<std::uint8_t>& body) {
  Bytes r;
  r.u8(opcode).u64(body.size()).raw(body);
  return r.get();
}

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  const auto& table = crc_table();
  std::uint32_t c = crc ^ 0xFFFFFFFFU;
  for (const std::uint8_t b : bytes) c = table[(c ^ b) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

Writer::Writer(const std::filesystem::path& file, WriterOptions options)
    : file_(file), options_(std::move(options)), out_(file, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error(file.string() + ": cannot be created");
  put(kMagic);
  Bytes header;
  header.str(options_.profile).str(options_.library);
  put_record(op::header, header.get());
}

Writer::~Writer() {
  if (closed_ || !out_.is_open()) return;
  try {
    close();
  } catch (const std::exception& e) {
    log::get("mcap")->error("{}", e.what());
  }
}

void Writer::put(std::span<const std::uint8_t> bytes) {
  out_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw std::runtime_error(file_.string() + ": write failed (disk full?)");
  offset_ += bytes.size();
  crc_ = crc32(bytes, crc_);
}

void Writer::put_record(std::uint8_t opcode, const std::vector<std::uint8_t>& body) { put(record(opcode, body)); }

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, std::string(name), std::string(encoding), std::string(data)});
  Bytes b;
  b.u16(id).str(name).str(encoding).blob32(bytes_of(data));
  put_record(op::schema, b.get());
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                                  const Metadata& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back({id, schema, std::string(topic), std::string(message_encoding), metadata});
  Bytes b;
  b.u16(id).u16(schema).str(topic).str(message_encoding).map(metadata);
  put_record(op::channel, b.get());
  return id;
}

void Writer::write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  if (channel >= channels_.size()) throw std::invalid_argument("MCAP message on unknown channel");
  Bytes b;
  b.u16(channel).u32(sequence).u64(log_time_ns).u64(publish_time_ns).raw(data);
  if (chunk_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  chunk_index_[channel].emplace_back(log_time_ns, chunk_.size());
  const auto rec = record(op::message, b.get());
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  start_ns_ = message_count_ == 0 ? log_time_ns : std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void Writer::add_metadata(std::string_view name, const Metadata& metadata) {
  Bytes b;
  b.str(name).map(metadata);
  metadata_index_.emplace_back(std::string(name), offset_);
  const auto rec = record(op::metadata, b.get());
  metadata_lengths_.push_back(rec.size());
  put(rec);
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{.start_ns = chunk_start_ns_,
                   .end_ns = chunk_end_ns_,
                   .offset = offset_,
                   .length = 0,
                   .message_index_offsets = {},
                   .message_index_length = 0,
                   .uncompressed_size = chunk_.size()};
  Bytes b;
  b.u64(chunk_start_ns_).u64(chunk_end_ns_).u64(chunk_.size()).u32(crc32(chunk_)).str("").u64(chunk_.size()).raw(chunk_);
  put_record(op::chunk, b.get());
  index.length = offset_ - index.offset;
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Bytes entries_bytes;
    for (const auto& [t, off] : entries) entries_bytes.u64(t).u64(off);
    Bytes m;
    m.u16(channel).blob32(entries_bytes.get());
    index.message_index_offsets[channel] = offset_;
    put_record(op::message_index, m.get());
  }
  index.message_index_length = offset_ - indexes_start;
  chunks_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
}

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  Bytes data_end;
  data_end.u32(crc_);
  put_record(op::data_end, data_end.get());

  const std::uint64_t summary_start = offset_;
  crc_ = 0;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](std::uint8_t opcode, auto&& write_records) {
    const std::uint64_t start = offset_;
    write_records();
    if (offset_ > start) groups.push_back({opcode, start, offset_ - start});
  };
  group(op::schema, [&] {
    for (const auto& s : schemas_) {
      Bytes b;
      b.u16(s.id).str(s.name).str(s.encoding).blob32(bytes_of(s.data));
      put_record(op::schema, b.get());
    }
  });
  group(op::channel, [&] {
    for (const auto& c : channels_) {
      Bytes b;
      b.u16(c.id).u16(c.schema).str(c.topic).str(c.encoding).map(c.metadata);
      put_record(op::channel, b.get());
    }
  });
  group(op::statistics, [&] {
    Bytes counts;
    for (const auto& [channel, n] : channel_counts_) counts.u16(channel).u64(n);
    Bytes b;
    b.u64(message_count_)
        .u16(static_cast<std::uint16_t>(schemas_.size()))
        .u32(static_cast<std::uint32_t>(channels_.size()))
        .u32(0)
        .u32(static_cast<std::uint32_t>(metadata_index_.size()))
        .u32(static_cast<std::uint32_t>(chunks_.size()))
        .u64(start_ns_)
        .u64(end_ns_)
        .blob32(counts.get());
    put_record(op::statistics, b.get());
  });
  group(op::chunk_index, [&] {
    for (const ChunkIndex& c : chunks_) {
      Bytes offsets;
      for (const auto& [channel, off] : c.message_index_offsets) offsets.u16(channel).u64(off);
      Bytes b;
      b.u64(c.start_ns)
          .u64(c.end_ns)
          .u64(c.offset)
          .u64(c.length)
          .blob32(offsets.get())
          .u64(c.message_index_length)
          .str("")
          .u64(c.uncompressed_size)
          .u64(c.uncompressed_size);
      put_record(op::chunk_index, b.get());
    }
  });
  group(op::metadata_index, [&] {
    for (std::size_t i = 0; i < metadata_index_.size(); ++i) {
      Bytes b;
      b.u64(metadata_index_[i].second).u64(metadata_lengths_[i]).str(metadata_index_[i].first);
      put_record(op::metadata_index, b.get());
    }
  });
  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    Bytes b;
    b.u8(g.opcode).u64(g.start).u64(g.length);
    put_record(op::summary_offset, b.get());
  }
  // The footer's CRC covers the summary sections and the footer's own fields before it.
  Bytes footer_head;
  footer_head.u8(op::footer).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  put(footer_head.get());
  Bytes tail;
  tail.u32(crc_);
  put(tail.get());
  put(kMagic);
  out_.close();
  if (!out_) throw std::runtime_error(file_.string() + ": cannot be closed (disk full?)");
}

}  // namespace sunfleet::mcap
