#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <sunfleet/dds/reader.hpp>
#include <sunfleet/dds/writer.hpp>

#include "core.hpp"

namespace sunfleet::dds_io::detail {

namespace {

/// Matched-endpoint count kept up to date by a listener, so that callers can wait on it.
class MatchCounter {
 public:
  void set(int current) {
    {
      const std::lock_guard lock(mutex_);
      current_ = current;
    }
    changed_.notify_all();
  }
  int current() const {
    const std::lock_guard lock(mutex_);
    return current_;
  }
  bool wait_for(int count, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return current_ >= count; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int current_ = 0;
};

/// Fast DDS 2.9 turns an instance NOT_ALIVE_NO_WRITERS silently when its last writer is lost or
/// deleted (no data-less sample is delivered) and keeps firing its deadline afterwards. Tracking
/// which writers feed which instances lets the reader report that transition itself and drop the
/// deadline noise of instances that nobody writes any more.
class InstanceTracker {
 public:
  /// A sample with data of `instance` from `writer`.
  void saw(const Handle& instance, const Handle& writer) {
    const std::lock_guard lock(mutex_);
    Instance& i = instances_[instance];
    i.writers.insert(writer);
    i.alive = true;
  }

  /// A data-less sample: the instance is not alive any more. True when it was alive until now.
  bool ended(const Handle& instance) {
    const std::lock_guard lock(mutex_);
    Instance& i = instances_[instance];
    return std::exchange(i.alive, false);
  }

  /// `writer` is gone or lost its liveliness; returns the instances it leaves without a writer.
  std::vector<Handle> writer_lost(const Handle& writer) {
    const std::lock_guard lock(mutex_);
    std::vector<Handle> orphans;
    for (auto& [handle, i] : instances_) {
      if (i.writers.erase(writer) > 0 && i.writers.empty() && std::exchange(i.alive, false)) {
        orphans.push_back(handle);
      }
    }
    return orphans;
  }

  /// Whether `writer` has written data of `instance` that was kept.
  bool fed_by(const Handle& instance, const Handle& writer) const {
    const std::lock_guard lock(mutex_);
    const auto it = instances_.find(instance);
    return it != instances_.end() && it->second.writers.contains(writer);
  }

  /// Instances never seen count as alive.
  bool alive(const Handle& instance) const {
    const std::lock_guard lock(mutex_);
    const auto it = instances_.find(instance);
    return it == instances_.end() || it->second.alive;
  }

 private:
  struct Instance {
    std::set<Handle> writers;
    bool alive = true;
  };
  mutable std::mutex mutex_;
  std::map<Handle, Instance> instances_;
};

InstanceState state_of(fdds::InstanceStateKind kind) {
  switch (kind) {
    case fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE: return InstanceState::disposed;
    case fdds::NOT_ALIVE_NO_WRITERS_INSTANCE_STATE: return InstanceState::no_writers;
    default: return InstanceState::alive;
  }
}

SampleInfo convert(const fdds::SampleInfo& info) {
  return {
      .valid_data = info.valid_data,
      .instance_state = state_of(info.instance_state),
      .instance = to_handle(info.instance_handle),
      .writer = to_handle(info.publication_handle),
      .source_time = std::chrono::system_clock::time_point(
          std::chrono::duration_cast<std::chrono::system_clock::duration>(
              std::chrono::nanoseconds(info.source_timestamp.to_ns()))),
  };
}

eprosima::fastrtps::Duration_t to_duration(std::chrono::milliseconds timeout) {
  const auto ms = std::max<std::chrono::milliseconds::rep>(timeout.count(), 0);
  return {static_cast<std::int32_t>(ms / 1000), static_cast<std::uint32_t>(ms % 1000) * 1000000U};
}

}  // namespace

// --- writer -----------------------------------------------------------------------------------

/// How long a station's first sample to a vehicle waits for the new writer of the vehicle's
/// partition to match the vehicle's reader (a volatile command would be lost otherwise).
constexpr std::chrono::seconds first_match_timeout{3};

struct UntypedWriter::Impl final : fdds::DataWriterListener {
  std::shared_ptr<ParticipantCore> participant;
  std::shared_ptr<const TypeSupport> type;
  std::string topic;
  std::string profile;
  WriterCallbacks callbacks;
  fdds::Topic* fdds_topic = nullptr;
  fdds::DataWriterQos qos;
  /// A station with DDS-Security writes each vehicle's samples in the vehicle's partition, one
  /// DataWriter per vehicle (see dds_io::Security); otherwise there is one DataWriter.
  bool fan_out = false;

  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  std::mutex create_mutex;
  /// Every DataWriter with its publisher and the readers it matched; the DataWriter of each
  /// vehicle in fan-out mode.
  struct Endpoint {
    fdds::Publisher* publisher = nullptr;
    int matched = 0;
  };
  std::map<fdds::DataWriter*, Endpoint> endpoints;
  std::map<std::string, fdds::DataWriter*, std::less<>> by_vehicle;
  fdds::DataWriter* writer = nullptr;
  /// Fan-out: gives each vehicle discovery announces its writer within a tenth of a second, so
  /// that the vehicle sees a station (its link watchdog counts matched plan and command writers)
  /// before the station writes to it.
  std::jthread coverer;

  int matched_total() const {
    int total = 0;
    for (const auto& [w, e] : endpoints) total += e.matched;
    return total;
  }

  void on_publication_matched(fdds::DataWriter* w,
                              const fdds::PublicationMatchedStatus& status) override {
    {
      const std::lock_guard lock(mutex);
      endpoints[w].matched = status.current_count;
    }
    changed.notify_all();
    invoke_guarded(callbacks.on_matched, topic, "writer matched",
                   MatchEvent{status.current_count, status.current_count_change,
                              to_handle(status.last_subscription_handle)});
  }

  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& status) override {
    sunfleet::log::get("dds")->warn(
        "{}: a reader asks for QoS this writer does not offer "
        "(policy id {}); use the matching profiles",
        topic, status.last_policy_id);
  }

  fdds::DataWriter* create(fdds::Publisher* publisher, const std::string& what) {
    fdds::DataWriter* w = publisher->create_datawriter(
        fdds_topic, qos, this,
        fdds::StatusMask::publication_matched() << fdds::StatusMask::offered_incompatible_qos());
    if (w == nullptr) {
      fail<std::runtime_error>("Fast DDS cannot create a writer on '" + topic + "'" + what +
                               " with profile '" + profile +
                               "' (see the dds log; with DDS-Security: do the permissions allow "
                               "it?)");
    }
    return w;
  }

  /// The DataWriter of `vehicle`'s partition, created on first use; the bool says it is new.
  std::pair<fdds::DataWriter*, bool> writer_of(const std::string& vehicle) {
    if (vehicle.empty() || vehicle.find_first_of("*?[]\\") != std::string::npos) {
      fail<std::invalid_argument>(topic + ": vehicle id '" + vehicle +
                                  "' cannot name a DDS partition (empty or a wildcard)");
    }
    // Fast DDS may call the listener from inside create_datawriter: `mutex` is not held then.
    const std::lock_guard creating(create_mutex);
    {
      const std::lock_guard lock(mutex);
      if (const auto it = by_vehicle.find(vehicle); it != by_vehicle.end()) {
        return {it->second, false};
      }
    }
    fdds::Publisher* publisher = participant->partition_publisher(vehicle);
    fdds::DataWriter* w = create(publisher, " in partition '" + vehicle + "'");
    const std::lock_guard lock(mutex);
    by_vehicle.emplace(vehicle, w);
    endpoints[w].publisher = publisher;
    return {w, true};
  }

  /// Fan-out: a writer for every vehicle partition whose reader discovery announced.
  void cover_discovered_readers() {
    for (const std::string& p : participant->remote_readers().partitions_of(topic)) {
      if (p.find_first_of("*?[]\\") == std::string::npos) writer_of(p);
    }
  }

  void cover_until(const std::stop_token& stop) {
    std::mutex m;
    std::condition_variable_any tick;
    std::unique_lock lock(m);
    bool reported = false;
    while (!tick.wait_for(lock, stop, std::chrono::milliseconds(100), [] { return false; }) &&
           !stop.stop_requested()) {
      try {
        cover_discovered_readers();
      } catch (const std::exception& e) {
        if (!std::exchange(reported, true)) {
          sunfleet::log::get("dds")->error("{}: {}", topic, e.what());
        }
      }
    }
  }

  fdds::DataWriter* writer_for(const void* sample) {
    if (!fan_out) return writer;
    const std::string vehicle = type->key_of(sample);
    const auto found = writer_of(vehicle);
    fdds::DataWriter* const w = found.first;  // a plain variable: clang 14 lambdas cannot capture bindings
    if (found.second && participant->remote_readers().partitions_of(topic).contains(vehicle)) {
      std::unique_lock lock(mutex);
      changed.wait_for(lock, first_match_timeout, [&] { return endpoints[w].matched > 0; });
    }
    return w;
  }

  void destroy() {
    if (coverer.joinable()) {
      coverer.request_stop();
      coverer.join();
    }
    std::map<fdds::DataWriter*, Endpoint> gone;
    {
      const std::lock_guard lock(mutex);
      gone.swap(endpoints);
    }
    for (const auto& [w, e] : gone) e.publisher->delete_datawriter(w);
  }

  void check_key(const void* sample) const {
    if (!type->key_fits(sample)) {
      fail<std::invalid_argument>(topic + ": the key of the sample is too long for " +
                                  type->name() + " (report ids have at most 255 characters)");
    }
  }
};

UntypedWriter::UntypedWriter(std::shared_ptr<ParticipantCore> participant,
                             std::shared_ptr<const TypeSupport> type, std::string_view topic,
                             std::string_view profile, WriterCallbacks callbacks)
    : impl_(std::make_unique<Impl>()) {
  impl_->participant = std::move(participant);
  impl_->type = std::move(type);
  impl_->topic = std::string(topic);
  impl_->profile = std::string(profile);
  impl_->callbacks = std::move(callbacks);
  impl_->fan_out = impl_->participant->role() == Role::station && impl_->type->per_vehicle();

  fdds::Publisher* publisher = impl_->participant->publisher();
  if (publisher->get_datawriter_qos_from_profile(impl_->profile, impl_->qos) !=
      ReturnCode::RETCODE_OK) {
    fail<std::invalid_argument>("QoS profiles file " +
                                impl_->participant->config().qos_file.string() +
                                " has no data_writer profile '" + impl_->profile + "'");
  }
  impl_->fdds_topic = impl_->participant->topic(topic, *impl_->type);
  if (impl_->fan_out) {
    impl_->coverer = std::jthread(
        [impl = impl_.get()](const std::stop_token& stop) { impl->cover_until(stop); });
  } else {
    fdds::DataWriter* w = impl_->create(publisher, "");
    const std::lock_guard lock(impl_->mutex);
    impl_->writer = w;
    impl_->endpoints[w].publisher = publisher;
  }
}

UntypedWriter::~UntypedWriter() {
  if (impl_) impl_->destroy();
}

UntypedWriter::UntypedWriter(UntypedWriter&&) noexcept = default;
UntypedWriter& UntypedWriter::operator=(UntypedWriter&& other) noexcept {
  if (this != &other) {
    if (impl_) impl_->destroy();
    impl_ = std::move(other.impl_);
  }
  return *this;
}

// Fast DDS takes samples as void* but only reads them.
void UntypedWriter::write(const void* sample) {
  impl_->check_key(sample);
  if (!impl_->writer_for(sample)->write(const_cast<void*>(sample))) {
    fail<std::runtime_error>(impl_->topic + ": Fast DDS refused the sample (history full?)");
  }
}

void UntypedWriter::dispose(const void* sample) {
  impl_->check_key(sample);
  if (impl_->writer_for(sample)->dispose(const_cast<void*>(sample), fdds::HANDLE_NIL) !=
      ReturnCode::RETCODE_OK) {
    fail<std::runtime_error>(impl_->topic + ": Fast DDS cannot dispose the instance");
  }
}

int UntypedWriter::matched() const {
  if (impl_->fan_out) impl_->cover_discovered_readers();
  const std::lock_guard lock(impl_->mutex);
  return impl_->matched_total();
}

bool UntypedWriter::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  // Fan-out writers appear as discovery announces vehicles: look again every slice.
  constexpr std::chrono::milliseconds slice{50};
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (impl_->fan_out) impl_->cover_discovered_readers();
    std::unique_lock lock(impl_->mutex);
    const auto now = std::chrono::steady_clock::now();
    const auto until = impl_->fan_out ? std::min(end, now + slice) : end;
    if (impl_->changed.wait_until(lock, until, [&] { return impl_->matched_total() >= count; })) {
      return true;
    }
    if (std::chrono::steady_clock::now() >= end) return false;
  }
}

const std::string& UntypedWriter::topic() const { return impl_->topic; }

// --- reader -----------------------------------------------------------------------------------

struct UntypedReader::Impl final : fdds::DataReaderListener {
  std::shared_ptr<ParticipantCore> participant;
  std::shared_ptr<const TypeSupport> type;
  std::string topic;
  ReaderHooks hooks;
  MatchCounter matched;
  fdds::DataReader* reader = nullptr;
  InstanceTracker instances;
  /// A station with DDS-Security keeps only the per-vehicle samples whose vehicle id is the
  /// partition their writer was admitted in (see dds_io::Security).
  bool bind_vehicle = false;
  std::mutex refused_mutex;
  std::set<std::pair<Handle, std::string>> refused;
  /// Where callback mode deserialises each sample; one per reader, reused.
  std::mutex scratch_mutex;
  std::shared_ptr<void> scratch;

  bool callback_mode() const { return static_cast<bool>(hooks.on_sample); }

  /// Updates the instance tracking with a taken sample; true when the sample reports news (data,
  /// or an instance that just stopped being alive).
  bool track(const void* data, const SampleInfo& info) {
    if (bind_vehicle && !admitted(data, info)) return false;
    if (info.valid_data) {
      instances.saw(info.instance, info.writer);
      // Taken late, after its writer went: the sample itself tells the instance state.
      if (info.instance_state != InstanceState::alive) instances.ended(info.instance);
      return true;
    }
    return instances.ended(info.instance);
  }

  /// Whether the sample's writer may speak for its vehicle; a refusal is logged once per writer
  /// and vehicle.
  bool admitted(const void* data, const SampleInfo& info) {
    if (!info.valid_data) return instances.fed_by(info.instance, info.writer);
    const std::string vehicle = type->key_of(data);
    if (participant->remote_writers().in_partition(info.writer, vehicle)) return true;
    const std::lock_guard lock(refused_mutex);
    if (refused.emplace(info.writer, vehicle).second) {
      sunfleet::log::get("dds")->warn(
          "{}: dropped a sample for vehicle '{}' from a writer not admitted in that vehicle's "
          "partition (another identity speaking for it?)",
          topic, vehicle);
    }
    return false;
  }

  void on_data_available(fdds::DataReader* r) override {
    const std::lock_guard lock(scratch_mutex);
    fdds::SampleInfo info;
    while (r->take_next_sample(scratch.get(), &info) == ReturnCode::RETCODE_OK) {
      const SampleInfo converted = convert(info);
      if (!track(scratch.get(), converted)) continue;
      if (converted.valid_data) {
        invoke_guarded(hooks.on_sample, topic, "sample", scratch.get(), converted);
      } else {
        invoke_guarded(hooks.on_instance_state, topic, "instance state", converted);
      }
    }
  }

  void writer_gone(const fdds::InstanceHandle_t& handle) {
    const Handle writer = to_handle(handle);
    for (const Handle& instance : instances.writer_lost(writer)) {
      invoke_guarded(hooks.on_instance_state, topic, "instance state",
                     SampleInfo{.valid_data = false,
                                .instance_state = InstanceState::no_writers,
                                .instance = instance,
                                .writer = writer,
                                .source_time = std::chrono::system_clock::now()});
    }
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    matched.set(status.current_count);
    invoke_guarded(hooks.on_matched, topic, "reader matched",
                   MatchEvent{status.current_count, status.current_count_change,
                              to_handle(status.last_publication_handle)});
    // Topics without a liveliness lease report a vanished writer only by unmatching it.
    if (status.current_count_change < 0) writer_gone(status.last_publication_handle);
  }

  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    invoke_guarded(
        hooks.on_liveliness_changed, topic, "liveliness",
        LivelinessEvent{status.alive_count, status.not_alive_count, status.alive_count_change,
                        status.not_alive_count_change, to_handle(status.last_publication_handle)});
    if (status.alive_count_change < 0) writer_gone(status.last_publication_handle);
  }

  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& status) override {
    const Handle instance = to_handle(status.last_instance_handle);
    if (!instances.alive(instance)) return;
    invoke_guarded(hooks.on_deadline_missed, topic, "deadline",
                   DeadlineEvent{status.total_count, instance});
  }

  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& status) override {
    sunfleet::log::get("dds")->warn(
        "{}: a writer does not offer the QoS this reader asks for "
        "(policy id {}); use the matching profiles",
        topic, status.last_policy_id);
  }

  void require_poll_mode(const char* what) const {
    if (callback_mode()) {
      throw std::logic_error(topic + ": " + what + " on a reader that delivers by callback");
    }
  }

  void destroy() { participant->subscriber()->delete_datareader(reader); }
};

UntypedReader::UntypedReader(std::shared_ptr<ParticipantCore> participant,
                             std::shared_ptr<const TypeSupport> type, std::string_view topic,
                             std::string_view profile, ReaderHooks hooks)
    : impl_(std::make_unique<Impl>()) {
  impl_->participant = std::move(participant);
  impl_->type = std::move(type);
  impl_->topic = std::string(topic);
  impl_->hooks = std::move(hooks);
  impl_->bind_vehicle =
      impl_->participant->role() == Role::station && impl_->type->per_vehicle();

  fdds::Subscriber* subscriber = impl_->participant->subscriber();
  fdds::DataReaderQos qos;
  if (subscriber->get_datareader_qos_from_profile(std::string(profile), qos) !=
      ReturnCode::RETCODE_OK) {
    fail<std::invalid_argument>("QoS profiles file " +
                                impl_->participant->config().qos_file.string() +
                                " has no data_reader profile '" + std::string(profile) + "'");
  }
  fdds::Topic* t = impl_->participant->topic(topic, *impl_->type);
  auto mask = fdds::StatusMask::subscription_matched()
              << fdds::StatusMask::liveliness_changed()
              << fdds::StatusMask::requested_deadline_missed()
              << fdds::StatusMask::requested_incompatible_qos();
  if (impl_->callback_mode()) {
    fdds::TypeSupport data_type = impl_->type->fastdds();
    impl_->scratch = std::shared_ptr<void>(
        data_type.create_data(), [data_type](void* data) mutable { data_type.delete_data(data); });
    mask << fdds::StatusMask::data_available();
  }
  impl_->reader = subscriber->create_datareader(t, qos, impl_.get(), mask);
  if (impl_->reader == nullptr) {
    fail<std::runtime_error>("Fast DDS cannot create a reader on '" + impl_->topic +
                             "' with profile '" + std::string(profile) + "' (see the dds log)");
  }
}

UntypedReader::~UntypedReader() {
  if (impl_) impl_->destroy();
}

UntypedReader::UntypedReader(UntypedReader&&) noexcept = default;
UntypedReader& UntypedReader::operator=(UntypedReader&& other) noexcept {
  if (this != &other) {
    if (impl_) impl_->destroy();
    impl_ = std::move(other.impl_);
  }
  return *this;
}

bool UntypedReader::take_next(void* data, SampleInfo& info) {
  impl_->require_poll_mode("take()");
  fdds::SampleInfo raw;
  while (impl_->reader->take_next_sample(data, &raw) == ReturnCode::RETCODE_OK) {
    info = convert(raw);
    if (impl_->track(data, info)) return true;
  }
  return false;
}

bool UntypedReader::wait(std::chrono::milliseconds timeout) {
  impl_->require_poll_mode("wait()");
  return impl_->reader->wait_for_unread_message(to_duration(timeout));
}

int UntypedReader::matched() const { return impl_->matched.current(); }

bool UntypedReader::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  return impl_->matched.wait_for(count, timeout);
}

const std::string& UntypedReader::topic() const { return impl_->topic; }

}  // namespace sunfleet::dds_io::detail
