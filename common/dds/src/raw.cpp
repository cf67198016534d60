#include <sunfleet/dds/raw.hpp>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/dds/topics.hpp>

#include "core.hpp"

namespace sunfleet::dds_io {

namespace {

using detail::fail;
namespace fdds = detail::fdds;
using detail::ReturnCode;
namespace rtps = eprosima::fastrtps::rtps;

template <class T>
TopicDescription describe(bool vehicle_keyed) {
  constexpr TopicSpec spec = topic_of(std::type_identity<T>{});
  return {spec.name, type_name<T>(), spec.writer_profile, spec.reader_profile, vehicle_keyed};
}

std::shared_ptr<const detail::TypeSupport> typed_support(std::string_view type) {
  using std::type_identity;
  if (type == type_name<msg::Telemetry>()) return detail::type_support(type_identity<msg::Telemetry>{});
  if (type == type_name<msg::CameraFrame>()) return detail::type_support(type_identity<msg::CameraFrame>{});
  if (type == type_name<msg::MissionPlan>()) return detail::type_support(type_identity<msg::MissionPlan>{});
  if (type == type_name<msg::MissionAck>()) return detail::type_support(type_identity<msg::MissionAck>{});
  if (type == type_name<msg::Command>()) return detail::type_support(type_identity<msg::Command>{});
  if (type == type_name<msg::AnomalyReport>()) return detail::type_support(type_identity<msg::AnomalyReport>{});
  return nullptr;
}

/// What a raw endpoint holds as "the sample": the serialized bytes, and the instance handle when
/// the caller knows it (writing a recorded sample); otherwise the key is computed from the bytes.
struct RawData {
  std::vector<std::uint8_t> payload;
  bool has_instance = false;
  rtps::InstanceHandle_t instance;
};

/// A Fast DDS type that carries serialized samples of a generated type unchanged: same name and
/// size bounds, so that it matches the typed endpoints of the other processes, and keys computed
/// by the generated type, so that instances are the ones the typed endpoints see.
class RawType final : public fdds::TopicDataType {
 public:
  explicit RawType(std::shared_ptr<const detail::TypeSupport> typed) : typed_(std::move(typed)) {
    const fdds::TypeSupport real = typed_->fastdds();
    setName(real.get_type_name().c_str());
    m_typeSize = real->m_typeSize;
    m_isGetKeyDefined = real->m_isGetKeyDefined;
    // No type object: matching by type name, as the generated types (built without one) do.
    auto_fill_type_object(false);
    auto_fill_type_information(false);
  }

  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    const auto& bytes = static_cast<RawData*>(data)->payload;
    if (bytes.size() > payload->max_size) return false;
    std::copy(bytes.begin(), bytes.end(), payload->data);
    payload->length = static_cast<std::uint32_t>(bytes.size());
    payload->encapsulation = bytes.size() >= 2 && bytes[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }

  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    auto* raw = static_cast<RawData*>(data);
    raw->payload.assign(payload->data, payload->data + payload->length);
    raw->has_instance = false;
    return true;
  }

  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawData*>(data)->payload.size()); };
  }

  void* createData() override { return new RawData(); }
  void deleteData(void* data) override { delete static_cast<RawData*>(data); }

  bool getKey(void* data, rtps::InstanceHandle_t* handle, bool force_md5) override {
    auto* raw = static_cast<RawData*>(data);
    if (raw->has_instance) {
      *handle = raw->instance;
      return true;
    }
    // Through the generated type: deserialize, then its own key hash. Its key buffer is shared.
    const std::lock_guard lock(key_mutex_);
    fdds::TypeSupport real = typed_->fastdds();
    void* sample = real.create_data();
    rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(raw->payload.size()));
    std::copy(raw->payload.begin(), raw->payload.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(raw->payload.size());
    bool ok = false;
    try {
      ok = real.deserialize(&payload, sample) && real.get_key(sample, handle, force_md5);
    } catch (const std::exception&) {
      ok = false;
    }
    real.delete_data(sample);
    return ok;
  }

 private:
  std::shared_ptr<const detail::TypeSupport> typed_;
  std::mutex key_mutex_;
};

std::shared_ptr<const detail::TypeSupport> raw_support(const TopicDescription& topic) {
  auto typed = typed_support(topic.type);
  if (!typed) {
    fail<std::invalid_argument>("topic '" + std::string(topic.name) + "': type '" + topic.type +
                                "' is not a sunfleet topic type");
  }
  // Raw endpoints write key hashes they were given, or that the generated type computed.
  return std::make_shared<const detail::TypeSupport>(
      fdds::TypeSupport(new RawType(typed)), [](const void*) { return true; },
      [typed](const void* sample) {
        return key_of(*find_topic(typed->name()), static_cast<const RawData*>(sample)->payload);
      },
      typed->per_vehicle(), true);
}

rtps::InstanceHandle_t to_instance(const Handle& h) {
  rtps::InstanceHandle_t out;
  for (std::size_t i = 0; i < h.size(); ++i) out.value[i] = h[i];
  return out;
}

std::chrono::system_clock::time_point to_time(const eprosima::fastrtps::rtps::Time_t& t) {
  return std::chrono::system_clock::time_point(std::chrono::duration_cast<std::chrono::system_clock::duration>(
      std::chrono::nanoseconds(t.to_ns())));
}

InstanceState state_of(fdds::InstanceStateKind kind) {
  switch (kind) {
    case fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE: return InstanceState::disposed;
    case fdds::NOT_ALIVE_NO_WRITERS_INSTANCE_STATE: return InstanceState::no_writers;
    default: return InstanceState::alive;
  }
}

class MatchCount {
 public:
  void set(int n) {
    {
      const std::lock_guard lock(mutex_);
      count_ = n;
    }
    changed_.notify_all();
  }
  int get() const {
    const std::lock_guard lock(mutex_);
    return count_;
  }
  bool wait_for(int n, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return count_ >= n; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int count_ = 0;
};

}  // namespace

const std::vector<TopicDescription>& sunfleet_topics() {
  static const std::vector<TopicDescription> topics{
      describe<msg::Telemetry>(true),   describe<msg::CameraFrame>(true),
      describe<msg::MissionPlan>(true), describe<msg::MissionAck>(true),
      describe<msg::Command>(true),     describe<msg::AnomalyReport>(false),
  };
  return topics;
}

const TopicDescription* find_topic(std::string_view name_or_type) {
  for (const TopicDescription& t : sunfleet_topics()) {
    if (t.name == name_or_type || t.type == name_or_type) return &t;
  }
  return nullptr;
}

std::string key_of(const TopicDescription& topic, std::span<const std::uint8_t> payload) {
  const auto typed = typed_support(topic.type);
  if (!typed) throw std::invalid_argument("type '" + topic.type + "' is not a sunfleet topic type");
  fdds::TypeSupport real = typed->fastdds();
  const std::shared_ptr<void> sample(real.create_data(), [real](void* p) mutable { real.delete_data(p); });
  detail::from_cdr(*typed, payload, sample.get());
  return typed->key_of(sample.get());
}

// --- reader -----------------------------------------------------------------------------------

struct RawReader::Impl final : fdds::DataReaderListener {
  std::shared_ptr<detail::ParticipantCore> participant;
  std::shared_ptr<const detail::TypeSupport> type;
  std::string topic;
  RawReaderCallbacks callbacks;
  MatchCount matched;
  fdds::DataReader* reader = nullptr;
  std::mutex take_mutex;
  RawData scratch;

  void on_data_available(fdds::DataReader* r) override {
    const std::lock_guard lock(take_mutex);
    fdds::SampleInfo info;
    for (;;) {
      scratch.payload.clear();
      if (r->take_next_sample(&scratch, &info) != ReturnCode::RETCODE_OK) break;
      RawSample sample;
      sample.info = {.valid_data = info.valid_data,
                     .instance_state = state_of(info.instance_state),
                     .instance = detail::to_handle(info.instance_handle),
                     .writer = detail::to_handle(info.publication_handle),
                     .source_time = to_time(info.source_timestamp)};
      sample.sequence = info.sample_identity.sequence_number().to64long();
      sample.reception_time = to_time(info.reception_timestamp);
      if (info.valid_data) sample.payload = std::move(scratch.payload);
      detail::invoke_guarded(callbacks.on_sample, topic, "raw sample", std::move(sample));
    }
  }

  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) override {
    detail::invoke_guarded(callbacks.on_sample_lost, topic, "sample lost",
                           SampleLostEvent{status.total_count, status.total_count_change});
  }

  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    matched.set(status.current_count);
    detail::invoke_guarded(callbacks.on_matched, topic, "reader matched",
                           MatchEvent{status.current_count, status.current_count_change,
                                      detail::to_handle(status.last_publication_handle)});
  }

  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& status) override {
    sunfleet::log::get("dds")->warn("{}: a writer does not offer the QoS this raw reader asks for (policy id {})",
                                    topic, status.last_policy_id);
  }
};

RawReader::RawReader(std::shared_ptr<detail::ParticipantCore> participant, const TopicDescription& topic,
                     RawReaderCallbacks callbacks)
    : impl_(std::make_unique<Impl>()) {
  impl_->participant = std::move(participant);
  impl_->type = raw_support(topic);
  impl_->topic = std::string(topic.name);
  impl_->callbacks = std::move(callbacks);
  fdds::Subscriber* subscriber = impl_->participant->subscriber();
  fdds::DataReaderQos qos;
  if (subscriber->get_datareader_qos_from_profile(std::string(topic.reader_profile), qos) != ReturnCode::RETCODE_OK) {
    fail<std::invalid_argument>("QoS profiles file " + impl_->participant->config().qos_file.string() +
                                " has no data_reader profile '" + std::string(topic.reader_profile) + "'");
  }
  fdds::Topic* t = impl_->participant->topic(topic.name, *impl_->type);
  const auto mask = fdds::StatusMask::data_available() << fdds::StatusMask::sample_lost()
                    << fdds::StatusMask::subscription_matched()
                    << fdds::StatusMask::requested_incompatible_qos();
  impl_->reader = subscriber->create_datareader(t, qos, impl_.get(), mask);
  if (impl_->reader == nullptr) {
    fail<std::runtime_error>("Fast DDS cannot create a raw reader on '" + impl_->topic + "' (see the dds log)");
  }
}

RawReader::~RawReader() {
  if (impl_) impl_->participant->subscriber()->delete_datareader(impl_->reader);
}
RawReader::RawReader(RawReader&&) noexcept = default;
RawReader& RawReader::operator=(RawReader&& other) noexcept {
  if (this != &other) {
    if (impl_) impl_->participant->subscriber()->delete_datareader(impl_->reader);
    impl_ = std::move(other.impl_);
  }
  return *this;
}

int RawReader::matched_writers() const { return impl_->matched.get(); }
bool RawReader::wait_for_writers(int count, std::chrono::milliseconds timeout) const {
  return impl_->matched.wait_for(count, timeout);
}
const std::string& RawReader::topic() const { return impl_->topic; }

// --- writer -----------------------------------------------------------------------------------

struct RawWriter::Impl final : fdds::DataWriterListener {
  std::shared_ptr<detail::ParticipantCore> participant;
  std::shared_ptr<const detail::TypeSupport> type;
  std::string topic;
  WriterCallbacks callbacks;
  MatchCount matched;
  fdds::DataWriter* writer = nullptr;
  std::mutex scratch_mutex;
  RawData scratch;

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    matched.set(status.current_count);
    detail::invoke_guarded(callbacks.on_matched, topic, "raw writer matched",
                           MatchEvent{status.current_count, status.current_count_change,
                                      detail::to_handle(status.last_subscription_handle)});
  }
};

RawWriter::RawWriter(std::shared_ptr<detail::ParticipantCore> participant, const TopicDescription& topic,
                     WriterCallbacks callbacks)
    : impl_(std::make_unique<Impl>()) {
  impl_->participant = std::move(participant);
  impl_->type = raw_support(topic);
  impl_->topic = std::string(topic.name);
  impl_->callbacks = std::move(callbacks);
  fdds::Publisher* publisher = impl_->participant->publisher();
  fdds::DataWriterQos qos;
  if (publisher->get_datawriter_qos_from_profile(std::string(topic.writer_profile), qos) != ReturnCode::RETCODE_OK) {
    fail<std::invalid_argument>("QoS profiles file " + impl_->participant->config().qos_file.string() +
                                " has no data_writer profile '" + std::string(topic.writer_profile) + "'");
  }
  fdds::Topic* t = impl_->participant->topic(topic.name, *impl_->type);
  impl_->writer = publisher->create_datawriter(t, qos, impl_.get(), fdds::StatusMask::publication_matched());
  if (impl_->writer == nullptr) {
    fail<std::runtime_error>("Fast DDS cannot create a raw writer on '" + impl_->topic + "' (see the dds log)");
  }
}

RawWriter::~RawWriter() {
  if (impl_) impl_->participant->publisher()->delete_datawriter(impl_->writer);
}
RawWriter::RawWriter(RawWriter&&) noexcept = default;
RawWriter& RawWriter::operator=(RawWriter&& other) noexcept {
  if (this != &other) {
    if (impl_) impl_->participant->publisher()->delete_datawriter(impl_->writer);
    impl_ = std::move(other.impl_);
  }
  return *this;
}

void RawWriter::write(std::span<const std::uint8_t> payload, const Handle& instance) {
  const std::lock_guard lock(impl_->scratch_mutex);
  RawData& d = impl_->scratch;
  d.payload.assign(payload.begin(), payload.end());
  d.has_instance = true;
  d.instance = to_instance(instance);
  if (impl_->writer->write(&d, d.instance) != ReturnCode::RETCODE_OK) {
    fail<std::runtime_error>(impl_->topic + ": Fast DDS refused a raw sample of " +
                             std::to_string(payload.size()) + " bytes");
  }
}

void RawWriter::dispose(const Handle& instance) {
  const std::lock_guard lock(impl_->scratch_mutex);
  RawData& d = impl_->scratch;
  d.payload.clear();
  d.has_instance = true;
  d.instance = to_instance(instance);
  if (impl_->writer->dispose(&d, d.instance) != ReturnCode::RETCODE_OK) {
    fail<std::runtime_error>(impl_->topic + ": Fast DDS cannot dispose an instance");
  }
}

void RawWriter::assert_liveliness() { impl_->writer->assert_liveliness(); }

int RawWriter::matched_readers() const { return impl_->matched.get(); }
bool RawWriter::wait_for_readers(int count, std::chrono::milliseconds timeout) const {
  return impl_->matched.wait_for(count, timeout);
}
const std::string& RawWriter::topic() const { return impl_->topic; }

}  // namespace sunfleet::dds_io
