#pragma once

// Internal to common/dds: the Fast DDS side of the typed layer.

#include <algorithm>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/dds/types.hpp>
#include <sunfleet/log/log.hpp>

namespace sunfleet::dds_io::detail {

// Not `dds`: Fast DDS's headers declare a global namespace of that name.
namespace fdds = ::eprosima::fastdds::dds;
using ReturnCode = ::eprosima::fastrtps::types::ReturnCode_t;

/// Fast DDS type support of one generated type, plus what Fast DDS does not check itself.
class TypeSupport {
 public:
  /// `per_vehicle`: the type's key is a vehicle id (a per-vehicle topic, see dds_io::Security).
  TypeSupport(fdds::TypeSupport type, std::function<bool(const void*)> key_fits,
              std::function<std::string(const void*)> key_of, bool per_vehicle, bool raw = false)
      : type_(std::move(type)),
        key_fits_(std::move(key_fits)),
        key_of_(std::move(key_of)),
        per_vehicle_(per_vehicle),
        raw_(raw) {}

  /// A handle sharing the one type object (Fast DDS's TypeSupport is a shared pointer).
  fdds::TypeSupport fastdds() const { return type_; }
  std::string name() const { return type_.get_type_name(); }

  /// Whether the key of `sample` fits the type's key buffer; Fast DDS would throw from inside
  /// its write path otherwise.
  bool key_fits(const void* sample) const { return key_fits_(sample); }

  /// The key field's value of `sample` (vehicle id, report id).
  std::string key_of(const void* sample) const { return key_of_(sample); }

  /// Whether samples of this type belong to one vehicle (its key is the vehicle id).
  bool per_vehicle() const { return per_vehicle_; }

  /// Whether samples are serialized bytes (raw.hpp) rather than generated message objects.
  bool raw() const { return raw_; }

 private:
  fdds::TypeSupport type_;
  std::function<bool(const void*)> key_fits_;
  std::function<std::string(const void*)> key_of_;
  bool per_vehicle_;
  bool raw_;
};

/// The remote endpoints discovery announced, with the partitions they were admitted in (with
/// DDS-Security, access control has checked those partitions against the remote participant's
/// signed permissions before discovery reports the endpoint). Thread-safe.
class EndpointDirectory {
 public:
  void add(const Handle& endpoint, std::string topic, std::vector<std::string> partitions) {
    const std::lock_guard lock(mutex_);
    endpoints_[endpoint] = {std::move(topic), std::move(partitions)};
  }
  void remove(const Handle& endpoint) {
    const std::lock_guard lock(mutex_);
    endpoints_.erase(endpoint);
  }
  /// Whether `endpoint` is known and `partition` is one of its partitions.
  bool in_partition(const Handle& endpoint, const std::string& partition) const {
    const std::lock_guard lock(mutex_);
    const auto it = endpoints_.find(endpoint);
    if (it == endpoints_.end()) return false;
    const auto& parts = it->second.partitions;
    return std::find(parts.begin(), parts.end(), partition) != parts.end();
  }
  /// The partitions of the known endpoints of `topic`.
  std::set<std::string> partitions_of(std::string_view topic) const {
    const std::lock_guard lock(mutex_);
    std::set<std::string> out;
    for (const auto& [handle, e] : endpoints_) {
      if (e.topic == topic) out.insert(e.partitions.begin(), e.partitions.end());
    }
    return out;
  }
  /// How many known endpoints of `topic` there are.
  int count(std::string_view topic) const {
    const std::lock_guard lock(mutex_);
    return static_cast<int>(std::count_if(endpoints_.begin(), endpoints_.end(),
                                           [&](const auto& e) { return e.second.topic == topic; }));
  }

 private:
  struct Endpoint {
    std::string topic;
    std::vector<std::string> partitions;
  };
  mutable std::mutex mutex_;
  std::map<Handle, Endpoint> endpoints_;
};

/// What a participant with DDS-Security is in the fleet (the role file of its identity).
enum class Role { drone, station };

/// Fast DDS logs from its own thread: flush it so that its explanation comes out before the
/// exception (which may end the program).
template <class Exception>
[[noreturn]] void fail(const std::string& message) {
  fdds::Log::Flush();
  throw Exception(message);
}

Handle to_handle(const fdds::InstanceHandle_t& handle);

/// Calls a user callback on a Fast DDS thread, where an escaping exception would terminate.
/// `context` and `what` name it in the log (e.g. topic and "sample").
template <class F, class... Args>
void invoke_guarded(const F& callback, std::string_view context, std::string_view what,
                    Args&&... args) {
  if (!callback) return;
  try {
    callback(std::forward<Args>(args)...);
  } catch (const std::exception& e) {
    sunfleet::log::get("dds")->error("{}: {} callback threw: {}", context, what, e.what());
  }
}

/// One DDS participant with one publisher, one subscriber and the topics its endpoints use.
class ParticipantCore {
 public:
  explicit ParticipantCore(ParticipantConfig config);
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  /// The topic `name` of `type`, created on first use. Thread-safe.
  fdds::Topic* topic(std::string_view name, const TypeSupport& type);

  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  const ParticipantConfig& config() const { return config_; }

  /// With DDS-Security: the role of this participant's identity; empty without.
  std::optional<Role> role() const { return role_; }
  /// Remote writers and readers discovered so far (kept with DDS-Security only).
  const EndpointDirectory& remote_writers() const { return listener_.writers; }
  const EndpointDirectory& remote_readers() const { return listener_.readers; }

  /// A publisher of its own for the per-vehicle writers of `partition` (a station with
  /// DDS-Security). Thread-safe; deleted with the participant.
  fdds::Publisher* partition_publisher(const std::string& partition);

 private:
  class Listener final : public fdds::DomainParticipantListener {
   public:
    Listener(std::function<void(const PeerEvent&)> on_peer, bool track_endpoints)
        : on_peer_(std::move(on_peer)), track_endpoints_(track_endpoints) {}
    void on_participant_discovery(
        fdds::DomainParticipant* participant,
        eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
    void on_publisher_discovery(fdds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
    void on_subscriber_discovery(fdds::DomainParticipant* participant,
                                 eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

    EndpointDirectory writers;
    EndpointDirectory readers;

   private:
    std::function<void(const PeerEvent&)> on_peer_;
    bool track_endpoints_;
  };

  ParticipantConfig config_;
  std::optional<Role> role_;
  Listener listener_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, fdds::Topic*, std::less<>> topics_;
  /// Per registered type name, whether it was registered raw: one participant cannot carry a
  /// type both ways (Fast DDS registers a type per name).
  std::map<std::string, bool, std::less<>> raw_types_;
  std::mutex publishers_mutex_;
  std::map<std::string, fdds::Publisher*, std::less<>> partition_publishers_;
};

}  // namespace sunfleet::dds_io::detail
