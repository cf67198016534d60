#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/station/commands.hpp>
#include <sunfleet/station/dispatcher.hpp>
#include <sunfleet/station/fleet_link.hpp>
#include <sunfleet/station/fleet.hpp>
#include <sunfleet/station/plan.hpp>

namespace sunfleet::station {

struct StationConfig {
  /// DDS domain; the CLI takes it from --domain or SUNFLEET_DOMAIN.
  int domain = 0;
  /// Participant profile of the QoS file; empty: the localhost default.
  std::string profile{};
  RegistryConfig registry{};
  DispatchPolicy dispatch{};
  /// How often stale vehicles are looked for.
  std::chrono::milliseconds housekeeping_period{100};
  /// The first command_seq of each vehicle; 0: first_sequence_at(now).
  std::uint64_t first_command_seq = 0;
  /// DDS-Security identity (a station of the fleet PKI); empty: none.
  std::optional<dds_io::Security> security{};
};

/// Telemetry samples refused before they reached the fleet registry (sample_checks.hpp).
struct RefusedSamples {
  std::uint64_t count = 0;
  std::string last_vehicle;
  std::string last_reason;
};

/// The station on DDS: the thin shell that feeds the fleet registry from the Telemetry topic
/// (samples and the end of each vehicle's stream), writes MissionPlan and Command samples and
/// hands MissionAck samples to the dispatcher. The only part of the station that knows DDS.
/// Thread-safe; not movable (DDS callbacks hold on to it).
class StationNode final : public FleetLink {
 public:
  /// Throws what dds_io::Participant throws for a bad domain, profile or QoS file.
  explicit StationNode(StationConfig config = {});
  ~StationNode() override;
  StationNode(const StationNode&) = delete;
  StationNode& operator=(const StationNode&) = delete;

  FleetRegistry& fleet() override;
  const FleetRegistry& fleet() const;

  /// Writes `plan` for `vehicle_id` and blocks until the vehicle answers or the dispatch policy's
  /// attempts have all timed out (at most attempts × ack_timeout, plus up to one ack_timeout
  /// waiting for the DDS endpoints of the vehicles already seen to match). Throws
  /// std::invalid_argument for empty ids or while a plan for that vehicle is being dispatched.
  /// A plan for a duplicate id (FleetRegistry) is not written: rejected, with the reason. In the
  /// station's first two seconds, and while a matched telemetry writer has not been heard, it first
  /// waits (up to one ack_timeout) so that a second vehicle under the same id is seen.
  DispatchResult dispatch(const std::string& vehicle_id, const Plan& plan) override;

  /// Writes one command to one vehicle; returns it with its sequence number. Throws
  /// DuplicateVehicle for a duplicate id, after the same wait as dispatch().
  Command command(const std::string& vehicle_id, CommandKind kind) override;
  /// The command to every vehicle online or degraded now and not a duplicate id, in id order.
  std::vector<Command> command_all(CommandKind kind) override;

  /// Waits, at most `timeout`, until a second vehicle under an id already heard would be seen:
  /// the station has run for two seconds (discovery of the vehicles already flying) and every
  /// telemetry writer it matched has been heard, a quarter second ago or more (two writers on
  /// one instance show as a duplicate only once both alternate). dispatch() and command() call it.
  void settle_identities(std::chrono::milliseconds timeout);

  /// Waits until the plan and command writers reach a reader, and the ack reader a writer, of
  /// every vehicle online (counted: DDS does not say whose endpoint matched). Commands are not
  /// kept for late readers: call this before commanding vehicles just discovered.
  bool wait_for_endpoints(std::chrono::milliseconds timeout) const;

  int domain() const;
  /// The telemetry samples refused so far, with the reason of the latest.
  RefusedSamples refused() const;
  /// The participant profile it runs with (sunfleet_secure for the default one made secure).
  const std::string& profile() const;
  /// The DDS-Security identity it runs with; empty: none.
  const std::optional<dds_io::Security>& security() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunfleet::station
