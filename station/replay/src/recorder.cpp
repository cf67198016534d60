#include <sunfleet/replay/recorder.hpp>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/dds/raw.hpp>
#include <sunfleet/log/log.hpp>
#include <sunfleet/msg/idl_text.hpp>
#include <sunfleet/recording/writer.hpp>

namespace sunfleet::replay {

namespace {

std::string read_text_file(const std::filesystem::path& file, std::string_view what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(fmt::format("{} {}: cannot be read", what, file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

recording::Handle to_recording(const dds_io::Handle& h) { return h; }

recording::SampleKind kind_of(const dds_io::SampleInfo& info) {
  if (info.valid_data) return recording::SampleKind::data;
  return info.instance_state == dds_io::InstanceState::disposed ? recording::SampleKind::disposed
                                                                 : recording::SampleKind::no_writers;
}

}  // namespace

/// One recorded topic: its reader and counters, updated on the reader's Fast DDS thread.
struct TopicRecorder {
  const dds_io::TopicDescription* topic = nullptr;
  int id = 0;
  mutable std::mutex mutex;
  TopicStats stats;
  std::map<dds_io::Handle, std::int64_t> last_sequence;  ///< per writer
  bool warned_undecodable = false;
  std::optional<dds_io::RawReader> reader;
};

struct Recorder::Impl {
  RecorderConfig config;
  std::optional<recording::Writer> writer;
  std::optional<dds_io::Participant> participant;
  std::vector<std::unique_ptr<TopicRecorder>> topics;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  mutable std::mutex mutex;
  bool stopped = false;
  RecorderStats final_stats;

  void receive(TopicRecorder& t, dds_io::RawSample&& raw) {
    recording::Sample s;
    s.topic = t.id;
    s.instance = to_recording(raw.info.instance);
    s.writer = to_recording(raw.info.writer);
    s.sequence = raw.sequence;
    s.source_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(raw.info.source_time.time_since_epoch()).count();
    s.kind = kind_of(raw.info);
    bool undecodable = false;
    if (raw.info.valid_data) {
      try {
        s.key = dds_io::key_of(*t.topic, raw.payload);
      } catch (const std::invalid_argument& e) {
        undecodable = true;
        const std::lock_guard lock(t.mutex);
        if (!std::exchange(t.warned_undecodable, true)) {
          log::get("replay")->warn("{}: a sample of {} does not deserialize, recorded as it came: {}",
                                   config.file.string(), t.topic->name, e.what());
        }
      }
    }
    const auto bytes = static_cast<std::int64_t>(raw.payload.size());
    s.payload = std::move(raw.payload);
    {
      const std::lock_guard lock(t.mutex);
      ++t.stats.samples;
      t.stats.bytes += bytes;
      if (undecodable) ++t.stats.undecodable;
      if (raw.info.valid_data) {
        const auto [it, first] = t.last_sequence.try_emplace(raw.info.writer, raw.sequence);
        if (!first) {
          if (raw.sequence > it->second + 1) t.stats.lost += raw.sequence - it->second - 1;
          it->second = std::max(it->second, raw.sequence);
        }
      }
    }
    writer->write(std::move(s));
  }

  RecorderStats collect() const {
    RecorderStats out;
    for (const auto& t : topics) {
      const std::lock_guard lock(t->mutex);
      out.topics.push_back(t->stats);
      out.samples += t->stats.samples;
      out.lost += t->stats.lost;
    }
    const recording::WriterStats w = writer->stats();
    out.written = w.written;
    out.dropped = w.dropped;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    out.file = config.file;
    return out;
  }
};

Recorder::Recorder(RecorderConfig config) : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.config = std::move(config);
  std::vector<const dds_io::TopicDescription*> chosen;
  if (r.config.topics.empty()) {
    for (const auto& t : dds_io::sunfleet_topics()) chosen.push_back(&t);
  } else {
    for (const std::string& name : r.config.topics) {
      const auto* t = dds_io::find_topic(name);
      if (t == nullptr) {
        std::string known;
        for (const auto& k : dds_io::sunfleet_topics()) known += (known.empty() ? "" : ", ") + std::string(k.name);
        throw std::invalid_argument(fmt::format("unknown topic '{}' (known: {})", name, known));
      }
      chosen.push_back(t);
    }
  }
  recording::Metadata metadata = std::move(r.config.metadata);
  if (!r.config.field_file.empty()) {
    metadata.field_name = r.config.field_file.string();
    metadata.field_json = read_text_file(r.config.field_file, "field file");
  }
  metadata.software_version = SUNFLEET_VERSION;
  metadata.idl = std::string(msg::idl_text);
  metadata.domain = r.config.domain;
  try {
    r.writer.emplace(r.config.file, std::move(metadata));
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
  for (const auto* t : chosen) {
    auto tr = std::make_unique<TopicRecorder>();
    tr->topic = t;
    tr->stats.topic = std::string(t->name);
    tr->id = r.writer->topic(t->name, t->type, t->vehicle_keyed ? "vehicle_id" : "report_id");
    r.topics.push_back(std::move(tr));
  }
  dds_io::ParticipantConfig pc{.domain = r.config.domain,
                               .qos_file = r.config.qos_file,
                               .name = "sunfleet-replay record",
                               .security = r.config.security};
  if (!r.config.profile.empty()) pc.profile = r.config.profile;
  r.participant.emplace(std::move(pc));
  for (auto& t : r.topics) {
    TopicRecorder* tr = t.get();
    tr->reader.emplace(r.participant->raw_reader(
        *tr->topic, {.on_sample = [this, tr](dds_io::RawSample&& s) { impl_->receive(*tr, std::move(s)); },
                     .on_sample_lost =
                         [tr](const dds_io::SampleLostEvent& e) {
                           const std::lock_guard lock(tr->mutex);
                           tr->stats.dds_lost = e.total;
                         },
                     .on_matched = {}}));
  }
  log::get("replay")->info("recording domain {} into {}", r.config.domain, r.config.file.string());
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (const std::exception& e) {
    log::get("replay")->error("{}", e.what());
  }
}

RecorderStats Recorder::stats() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->stopped ? impl_->final_stats : impl_->collect();
}

void Recorder::set_metadata(std::string_view key, std::string_view value) { impl_->writer->set_metadata(key, value); }

RecorderStats Recorder::stop() {
  Impl& r = *impl_;
  const std::lock_guard lock(r.mutex);
  if (r.stopped) return r.final_stats;
  r.stopped = true;
  // Readers first, so that no callback writes into a closed file.
  for (auto& t : r.topics) t->reader.reset();
  r.participant.reset();
  r.writer->close();
  r.final_stats = r.collect();
  return r.final_stats;
}

const std::filesystem::path& Recorder::file() const { return impl_->config.file; }

}  // namespace sunfleet::replay
