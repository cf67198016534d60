#pragma once

// Internal to common/dds: the Fast DDS side of the typed layer.

#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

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
  TypeSupport(fdds::TypeSupport type, std::function<bool(const void*)> key_fits,
              std::function<std::string(const void*)> key_of, bool raw = false)
      : type_(std::move(type)),
        key_fits_(std::move(key_fits)),
        key_of_(std::move(key_of)),
        raw_(raw) {}

  /// A handle sharing the one type object (Fast DDS's TypeSupport is a shared pointer).
  fdds::TypeSupport fastdds() const { return type_; }
  std::string name() const { return type_.get_type_name(); }

  /// Whether the key of `sample` fits the type's key buffer; Fast DDS would throw from inside
  /// its write path otherwise.
  bool key_fits(const void* sample) const { return key_fits_(sample); }

  /// The key field's value of `sample` (vehicle id, report id).
  std::string key_of(const void* sample) const { return key_of_(sample); }

  /// Whether samples are serialized bytes (raw.hpp) rather than generated message objects.
  bool raw() const { return raw_; }

 private:
  fdds::TypeSupport type_;
  std::function<bool(const void*)> key_fits_;
  std::function<std::string(const void*)> key_of_;
  bool raw_;
};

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

 private:
  class Listener final : public fdds::DomainParticipantListener {
   public:
    explicit Listener(std::function<void(const PeerEvent&)> on_peer)
        : on_peer_(std::move(on_peer)) {}
    void on_participant_discovery(
        fdds::DomainParticipant* participant,
        eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

   private:
    std::function<void(const PeerEvent&)> on_peer_;
  };

  ParticipantConfig config_;
  Listener listener_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, fdds::Topic*, std::less<>> topics_;
  /// Per registered type name, whether it was registered raw: one participant cannot carry a
  /// type both ways (Fast DDS registers a type per name).
  std::map<std::string, bool, std::less<>> raw_types_;
};

}  // namespace sunfleet::dds_io::detail
