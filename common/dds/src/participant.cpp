#include <sunfleet/dds/participant.hpp>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/logger.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <sunfleet/install/paths.hpp>

#include "core.hpp"

namespace sunfleet::dds_io {

namespace {

using detail::fail;
namespace fdds = detail::fdds;
using detail::ReturnCode;
namespace rtps = eprosima::fastrtps::rtps;

void check_domain(int domain, std::string_view origin) {
  if (domain < 0 || domain > max_domain) {
    fail<std::invalid_argument>(std::string(origin) + ": DDS domain id " + std::to_string(domain) +
                                " is outside [0, " + std::to_string(max_domain) + "]");
  }
}

/// Fast DDS messages go to the "dds" logger like everything else of the process.
class LogBridge final : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    const auto level = entry.kind == fdds::Log::Kind::Error     ? spdlog::level::err
                       : entry.kind == fdds::Log::Kind::Warning ? spdlog::level::warn
                                                                : spdlog::level::debug;
    logger_->log(level, "[{}] {}", entry.context.category ? entry.context.category : "fastdds",
                 entry.message);
  }

 private:
  std::shared_ptr<spdlog::logger> logger_ = sunfleet::log::get("dds");
};

/// Fast DDS's logging and XML profiles are process-wide; set them up once per process and file.
void load_profiles(const std::filesystem::path& file) {
  static std::once_flag log_once;
  std::call_once(log_once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<LogBridge>());
  });
  if (std::error_code ec; !std::filesystem::is_regular_file(file, ec)) {
    fail<std::invalid_argument>("QoS profiles file " + file.string() +
                                " does not exist or is not a file (set SUNFLEET_QOS_FILE?)");
  }
  if (!std::ifstream(file)) {
    fail<std::invalid_argument>("QoS profiles file " + file.string() + " cannot be read");
  }
  // Fast DDS remembers the files it parsed and answers OK again for the same one.
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file.string()) !=
      ReturnCode::RETCODE_OK) {
    fail<std::invalid_argument>("QoS profiles file " + file.string() +
                                " is not valid Fast DDS XML (see the dds log above)");
  }
}

LocatorKind kind_of(const rtps::Locator_t& locator) {
  switch (locator.kind) {
    case LOCATOR_KIND_UDPv4: return LocatorKind::udp_v4;
    case LOCATOR_KIND_UDPv6: return LocatorKind::udp_v6;
    case LOCATOR_KIND_TCPv4: return LocatorKind::tcp_v4;
    case LOCATOR_KIND_TCPv6: return LocatorKind::tcp_v6;
    case LOCATOR_KIND_SHM: return LocatorKind::shm;
    default: return LocatorKind::other;
  }
}

template <class Locators>
std::vector<Locator> convert(const Locators& locators) {
  std::vector<Locator> out;
  for (const rtps::Locator_t& l : locators) {
    const LocatorKind kind = kind_of(l);
    const bool ip = kind != LocatorKind::shm && kind != LocatorKind::other;
    out.push_back({kind, ip ? rtps::IPLocator::ip_to_string(l) : std::string(), l.port});
  }
  return out;
}

/// A file of the PKI directory that must be there, as the file:// URI Fast DDS's plugins read.
std::string pki_file(const std::filesystem::path& file, const Security& security) {
  if (std::error_code ec; !std::filesystem::is_regular_file(file, ec)) {
    fail<std::invalid_argument>("secure participant '" + security.identity + "': " +
                                file.string() +
                                " is missing (make the fleet PKI with scripts/fleet-pki " +
                                security.dir.string() + " ...)");
  }
  return "file://" + std::filesystem::absolute(file).lexically_normal().string();
}

std::filesystem::path identity_dir(const Security& security) {
  return security.dir / "identities" / security.identity;
}

detail::Role read_role(const Security& security) {
  const auto file = identity_dir(security) / "role";
  pki_file(file, security);
  std::string role;
  std::ifstream(file) >> role;
  if (role == "drone") return detail::Role::drone;
  if (role == "station") return detail::Role::station;
  fail<std::invalid_argument>(file.string() + ": role '" + role +
                              "' is neither 'drone' nor 'station'");
}

/// The files of the identity; the plugins themselves come from the (secure) profile.
void add_security(fdds::DomainParticipantQos& qos, const Security& security,
                  const std::string& profile) {
  auto& properties = qos.properties().properties();
  const bool has_plugins = std::any_of(properties.begin(), properties.end(), [](const auto& p) {
    return p.name() == "dds.sec.auth.plugin";
  });
  if (!has_plugins) {
    fail<std::invalid_argument>("participant profile '" + profile +
                                "' does not select the DDS-Security plugins; use " +
                                std::string(secure_profile) + " or another secure profile");
  }
  const auto ca = pki_file(security.dir / "ca" / "ca.pem", security);
  const auto id = identity_dir(security);
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  properties.emplace_back(auth + "identity_ca", ca);
  properties.emplace_back(auth + "identity_certificate", pki_file(id / "cert.pem", security));
  properties.emplace_back(auth + "private_key", pki_file(id / "key.pem", security));
  properties.emplace_back(auth + "identity_crl",
                          pki_file(security.dir / "ca" / "crl.pem", security));
  properties.emplace_back(access + "permissions_ca", ca);
  properties.emplace_back(access + "governance",
                          pki_file(security.dir / "governance.p7s", security));
  properties.emplace_back(access + "permissions", pki_file(id / "permissions.p7s", security));
}

fdds::PartitionQosPolicy partition(const std::string& name) {
  fdds::PartitionQosPolicy policy;
  policy.push_back(name.c_str());
  return policy;
}

std::vector<std::string> names_of(const fdds::PartitionQosPolicy& policy) {
  return policy.getNames();
}

PeerStatus status_of(rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS status) {
  using S = rtps::ParticipantDiscoveryInfo;
  switch (status) {
    case S::DISCOVERED_PARTICIPANT: return PeerStatus::discovered;
    case S::CHANGED_QOS_PARTICIPANT: return PeerStatus::changed;
    case S::REMOVED_PARTICIPANT: return PeerStatus::removed;
    case S::DROPPED_PARTICIPANT: return PeerStatus::dropped;
  }
  return PeerStatus::changed;
}

}  // namespace

std::filesystem::path default_qos_file() {
  if (const char* env = std::getenv("SUNFLEET_QOS_FILE"); env != nullptr && *env != '\0') {
    return env;
  }
  try {
    return install::share_dir() / "sunfleet_qos.xml";
  } catch (const std::runtime_error& e) {
    fail<std::runtime_error>(std::string(e.what()) + "; set SUNFLEET_QOS_FILE");
  }
}

int domain_from_env_or(int fallback) {
  check_domain(fallback, "default domain");
  const char* env = std::getenv("SUNFLEET_DOMAIN");
  if (env == nullptr || *env == '\0') return fallback;
  const std::string_view text(env);
  int domain = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), domain);
  if (ec != std::errc() || end != text.data() + text.size()) {
    fail<std::invalid_argument>("SUNFLEET_DOMAIN='" + std::string(text) +
                                "' is not an integer DDS domain id");
  }
  check_domain(domain, "SUNFLEET_DOMAIN");
  return domain;
}

namespace detail {

Handle to_handle(const fdds::InstanceHandle_t& handle) {
  Handle out{};
  const rtps::octet* bytes = handle.value;
  std::copy_n(bytes, out.size(), out.begin());
  return out;
}

void ParticipantCore::Listener::on_participant_discovery(fdds::DomainParticipant*,
                                                         rtps::ParticipantDiscoveryInfo&& info) {
  if (!on_peer_) return;
  const rtps::ParticipantProxyData& peer = info.info;
  const PeerEvent event{
      .status = status_of(info.status),
      .name = peer.m_participantName.to_string(),
      .id = to_handle(fdds::InstanceHandle_t(peer.m_guid)),
      .metatraffic_unicast = convert(peer.metatraffic_locators.unicast),
      .metatraffic_multicast = convert(peer.metatraffic_locators.multicast),
      .default_unicast = convert(peer.default_locators.unicast),
      .default_multicast = convert(peer.default_locators.multicast),
  };
  invoke_guarded(on_peer_, "participant", "peer", event);
}

void ParticipantCore::Listener::on_publisher_discovery(fdds::DomainParticipant*,
                                                       rtps::WriterDiscoveryInfo&& info) {
  if (!track_endpoints_) return;
  const Handle id = to_handle(fdds::InstanceHandle_t(info.info.guid()));
  if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
    writers.remove(id);
  } else {
    writers.add(id, info.info.topicName().to_string(), names_of(info.info.m_qos.m_partition));
  }
}

void ParticipantCore::Listener::on_subscriber_discovery(fdds::DomainParticipant*,
                                                        rtps::ReaderDiscoveryInfo&& info) {
  if (!track_endpoints_) return;
  const Handle id = to_handle(fdds::InstanceHandle_t(info.info.guid()));
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
    readers.remove(id);
  } else {
    readers.add(id, info.info.topicName().to_string(), names_of(info.info.m_qos.m_partition));
  }
}

ParticipantCore::ParticipantCore(ParticipantConfig config)
    : config_(std::move(config)),
      role_(config_.security ? std::optional(read_role(*config_.security)) : std::nullopt),
      listener_(std::move(config_.on_peer), config_.security.has_value()) {
  if (config_.qos_file.empty()) config_.qos_file = default_qos_file();
  check_domain(config_.domain, "participant");
  load_profiles(config_.qos_file);
  if (config_.security && config_.profile == default_profile) {
    config_.profile = std::string(secure_profile);
  }

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(config_.profile, qos) != ReturnCode::RETCODE_OK) {
    fail<std::invalid_argument>("QoS profiles file " + config_.qos_file.string() +
                                " has no participant profile '" + config_.profile + "'");
  }
  if (!config_.name.empty()) qos.name(config_.name);
  if (config_.security) add_security(qos, *config_.security, config_.profile);
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(config_.domain), qos,
                                             &listener_, fdds::StatusMask::none());
  if (participant_ == nullptr) {
    fail<std::runtime_error>(
        "Fast DDS cannot create a participant with profile '" + config_.profile + "' on domain " +
        std::to_string(config_.domain) +
        (config_.security ? " as '" + config_.security->identity +
                                "' (is its certificate expired, revoked or not of the fleet CA? "
                                "see the dds log above)"
                          : std::string(" (see the dds log above)")));
  }
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (role_) {
    // A drone speaks and listens in its own partition only; a station listens in all of them
    // (and writes per-vehicle samples through partition_publisher()).
    const std::string own = *role_ == Role::drone ? config_.security->identity : "*";
    publisher_qos.partition(partition(own));
    subscriber_qos.partition(partition(own));
  }
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    fail<std::runtime_error>("Fast DDS cannot create the publisher and subscriber of profile '" +
                             config_.profile + "'");
  }
  sunfleet::log::get("dds")->debug("participant '{}' on domain {} from {}", config_.profile,
                                   config_.domain, config_.qos_file.string());
}

fdds::Publisher* ParticipantCore::partition_publisher(const std::string& name) {
  const std::lock_guard lock(publishers_mutex_);
  if (const auto it = partition_publishers_.find(name); it != partition_publishers_.end()) {
    return it->second;
  }
  fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
  qos.partition(partition(name));
  fdds::Publisher* publisher = participant_->create_publisher(qos);
  if (publisher == nullptr) {
    fail<std::runtime_error>("Fast DDS cannot create a publisher for partition '" + name + "'");
  }
  partition_publishers_.emplace(name, publisher);
  return publisher;
}

ParticipantCore::~ParticipantCore() {
  // Every writer and reader is gone (they own a reference to this), so only the topics, the
  // publishers and the subscriber are left.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* ParticipantCore::topic(std::string_view name, const TypeSupport& type) {
  const std::lock_guard lock(topics_mutex_);
  if (const auto kind = raw_types_.find(type.name());
      kind != raw_types_.end() && kind->second != type.raw()) {
    fail<std::invalid_argument>("type " + type.name() + " is already used " +
                                (kind->second ? "raw" : "typed") + " by this participant; " +
                                "raw and typed endpoints of one type need participants of their own");
  }
  if (const auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type.name()) {
      fail<std::invalid_argument>("topic '" + std::string(name) + "' already carries " +
                                  it->second->get_type_name() + ", not " + type.name());
    }
    return it->second;
  }
  if (participant_->find_type(type.name()).empty()) {
    if (type.fastdds().register_type(participant_) != ReturnCode::RETCODE_OK) {
      fail<std::runtime_error>("Fast DDS cannot register type " + type.name());
    }
    raw_types_.emplace(type.name(), type.raw());
  }
  fdds::Topic* topic =
      participant_->create_topic(std::string(name), type.name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    fail<std::invalid_argument>("Fast DDS cannot create topic '" + std::string(name) + "' of " +
                                type.name() + " (see the dds log above)");
  }
  topics_.emplace(std::string(name), topic);
  return topic;
}

}  // namespace detail

Participant::Participant(ParticipantConfig config)
    : core_(std::make_shared<detail::ParticipantCore>(std::move(config))) {}

Participant::~Participant() = default;
Participant::Participant(Participant&&) noexcept = default;
Participant& Participant::operator=(Participant&&) noexcept = default;

int Participant::domain() const { return core_->config().domain; }
const std::string& Participant::profile() const { return core_->config().profile; }

}  // namespace sunfleet::dds_io
