#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <sunfleet/station/clock.hpp>

namespace sunfleet::station {

/// The mission executor's state of a vehicle (the FlightState of the Telemetry topic).
enum class FlightState {
  idle,
  taking_off,
  flying_plan,
  holding,
  returning_home,
  landing,
  landed,
  failsafe,
};

/// "idle", "taking_off", "flying_plan", ...
std::string_view to_string(FlightState state);

/// One telemetry sample of a vehicle: what the station keeps of the Telemetry topic.
struct Telemetry {
  std::string vehicle_id;
  double stamp_s = 0.0;  ///< sim time of the state, s
  FlightState state = FlightState::idle;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    ///< world ENU, m
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  ///< world ENU, m/s
  Eigen::Vector3d attitude_rad = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw, rad
  double battery_percent = 0.0;                            ///< state of charge, 0..100 %
  std::string plan_id;                                     ///< the loaded plan, empty without one
  int waypoint_index = -1;        ///< index of the waypoint being flown to, -1 without a plan
  double tracking_error_m = 0.0;  ///< distance from the reference trajectory, m
  Eigen::Vector3d reference_m = Eigen::Vector3d::Zero();  ///< position the controller tracks, m
  /// Achieved u1 thrust (N), u2..u4 roll, pitch, yaw torques (N m); zero on the ground.
  Eigen::Vector4d inputs = Eigen::Vector4d::Zero();
};

/// Whether the station still hears a vehicle.
enum class Link { online, lost };

std::string_view to_string(Link link);

/// How far a vehicle is through its plan, from its telemetry.
struct PlanProgress {
  std::string plan_id;      ///< empty: no plan loaded
  int waypoint_index = -1;  ///< the waypoint being flown to, -1 without a plan
  /// Waypoints of the plan; 0 when the station does not know the plan (it was sent by another
  /// station, or before this one started).
  std::size_t total = 0;
  /// The vehicle has flown every waypoint of this plan: it reports the plan's length as its
  /// waypoint index, after having reported a smaller one since the station gave it the plan
  /// (so that an earlier flight of a plan sent again under the same id does not count).
  bool complete = false;
};

struct VehicleStatus {
  Telemetry telemetry;  ///< the latest sample
  Link link = Link::online;
  std::string lost_reason;  ///< why the vehicle was lost; empty while online
  TimePoint first_seen{};   ///< station clock at its first sample
  TimePoint last_seen{};    ///< station clock at its latest sample
  std::uint64_t samples = 0;
  PlanProgress progress;
};

enum class FleetEventKind {
  discovered,     ///< first sample of a vehicle
  state_changed,  ///< its flight state changed (previous says from what)
  progress,       ///< its plan or waypoint index changed
  lost,           ///< liveliness lost, stream ended or telemetry stale (reason says which)
  reappeared,     ///< a sample of a lost vehicle
};

std::string_view to_string(FleetEventKind kind);

/// A change the station saw, for a CLI or a GUI to show.
struct FleetEvent {
  FleetEventKind kind = FleetEventKind::discovered;
  std::string vehicle_id;
  TimePoint at{};                         ///< station clock
  double stamp_s = 0.0;                   ///< sim time of the vehicle's latest sample, s
  FlightState state = FlightState::idle;  ///< the state after the event
  std::optional<FlightState> previous;    ///< state_changed: the state before
  PlanProgress progress;                  ///< after the event
  std::string reason;                     ///< lost: why
};

/// The transport's opaque id of one vehicle's telemetry stream (the DDS instance handle), which
/// the transport's "stream ended" signal names instead of a vehicle id.
using StreamKey = std::array<std::uint8_t, 16>;

struct RegistryConfig {
  /// A vehicle whose latest sample is older than this on the station clock is lost. Not only a
  /// backstop: Fast DDS 2.9 reports the end of a writer's AUTOMATIC liveliness lease only when
  /// no other participant asserts the same kind (fixed upstream in Fast DDS PR 4501), so with
  /// two vehicles or more a killed one is otherwise seen lost only when its participant's 4 s
  /// lease ends. 1.5 s keeps the loss within two telemetry leases (2 × 1 s).
  std::chrono::milliseconds stale_after{1500};
};

/// The vehicles the station knows, built from their telemetry. Every method is thread-safe (one
/// mutex); the time of each input is given by the caller, so tests drive it with a fake clock.
/// Every change is queued as a FleetEvent: drain them regularly (drain_events / wait_events).
class FleetRegistry {
 public:
  /// Throws std::invalid_argument for a stale_after that is not positive.
  explicit FleetRegistry(RegistryConfig config = {});

  /// A sample received at `now`. `stream` identifies its stream for stream_ended(). Throws
  /// std::invalid_argument for an empty vehicle id.
  void ingest(const Telemetry& sample, TimePoint now, std::optional<StreamKey> stream = {});
  /// The stream of some vehicle ended (its writer lost liveliness, went away or disposed it);
  /// unknown streams are ignored: they never carried a sample.
  void stream_ended(const StreamKey& stream, std::string_view reason, TimePoint now);
  /// Marks every online vehicle whose latest sample is older than stale_after as lost.
  void expire(TimePoint now);
  /// The plan the station gave a vehicle, so that its progress knows the plan's length.
  void set_plan(const std::string& vehicle_id, const std::string& plan_id, std::size_t waypoints);

  /// Every vehicle, sorted by id.
  std::vector<VehicleStatus> snapshot() const;
  std::optional<VehicleStatus> find(const std::string& vehicle_id) const;

  /// The events queued since the last call, oldest first.
  std::vector<FleetEvent> drain_events();
  /// Like drain_events(), but waits up to `timeout` (real time) for one when none is queued.
  std::vector<FleetEvent> wait_events(std::chrono::milliseconds timeout);

 private:
  struct Record {
    VehicleStatus status;
    /// Plan lengths by plan id, from set_plan().
    std::map<std::string, std::size_t> plan_lengths;
    /// The current plan was seen unfinished since set_plan(), for PlanProgress::complete.
    bool plan_started = false;
  };

  void lose(Record& record, std::string reason, TimePoint now);
  void push(FleetEventKind kind, const Record& record, TimePoint now,
            std::optional<FlightState> previous = {}, std::string reason = {});
  static void update_progress(Record& record);

  RegistryConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable queued_;
  std::map<std::string, Record> vehicles_;
  std::map<StreamKey, std::string> streams_;
  std::vector<FleetEvent> events_;
};

}  // namespace sunfleet::station
